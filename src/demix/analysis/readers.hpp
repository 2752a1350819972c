#pragma once
// Readers for particle files: our snapshots.h5 (with contact frames), LAMMPS and LIGGGHTS
// `dump custom` text files, and LAMMPS/LIGGGHTS local contact dumps (SPEC §3.2a).
// A damaged or truncated file raises demix::InputError naming the file, the frame and the line.
#include <map>
#include <string>
#include <vector>

#include "demix/analysis/dataset.hpp"

namespace demix::analysis {

/// Reads every frame of our snapshots.h5 (docs/file-formats.md), with contacts where present.
Dataset read_snapshots(const std::string& path);

struct DumpOptions {
  /// Species name for each atom type (type t → "t" when absent).
  std::map<int, std::string> type_names;
  /// Atom types that are prescribed (frozen rough wall, moving boundary): motion = 0.
  std::vector<int> fixed_types;
  /// Seconds per step, to turn timesteps into times; 0: time = step.
  double dt = 0.0;
  bool liggghts = false;  ///< only changes the wording of messages
  /// false: vx vy vz may be absent (velocities 0), for readers that need only where the particles
  /// are (`demix image render`).
  bool require_velocity = true;
};

/// Reads a LAMMPS (or LIGGGHTS) `dump custom` text file: every frame, columns in any order;
/// needs id, type, radius (or diameter), x y z (or xu yu zu, or xs ys zs), vx vy vz (unless
/// !require_velocity); omegax/y/z optional. Triclinic boxes are refused. Species are the atom types in increasing
/// order.
Dataset read_lammps_dump(const std::string& path, const DumpOptions& opt);

/// Column layout of a local contact dump: 1-based column numbers of the first component.
/// Either `force` (total on i) or `fn` and `ft` (normal and tangential, summed); either `dx`
/// (x_i − x_j) or `branch` (x_j − x_i); `point` optional (else computed from the atoms).
struct ContactColumns {
  int id_i = 1, id_j = 2;
  int force = 0, fn = 3, ft = 6;
  int dx = 9, branch = 0;
  int point = 0;
};

/// Parses "--contact-columns" text: comma-separated name=column, e.g. "id_i=1,id_j=2,force=3,dx=6".
ContactColumns parse_contact_columns(const std::string& text);

/// Reads a local dump of contacts and attaches them to the frames of `atoms` with the same
/// timesteps (a frame of either file without its partner is an error). A pair listed twice in a
/// step (LAMMPS with `newton off` lists pairs across a periodic face from both sides) is kept once.
void read_lammps_contacts(const std::string& path, const ContactColumns& cols, Dataset& atoms);

}  // namespace demix::analysis
