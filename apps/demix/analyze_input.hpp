#pragma once
// Where `demix analyze` and its subcommands read particles from — a run directory of ours (or its
// snapshots.h5), or a LAMMPS/LIGGGHTS `dump custom` file with an optional local contact dump —
// and how to interpret them (species names of atom types, prescribed types, box, periodicity).
#include <limits>
#include <string>
#include <vector>

#include "demix/analysis/dataset.hpp"

namespace demix::app {

struct AnalysisInput {
  std::string input, format, contacts, contact_columns, type_names, fixed_types, periodic;
  std::vector<double> box;
  double from = -std::numeric_limits<double>::infinity(), to = std::numeric_limits<double>::infinity();
  double dt = 0.0;
  const char* type_names_option = "--type-names";  ///< how the command calls `type_names`, for messages
  bool require_velocity = true;  ///< false: a dump may lack vx vy vz (`image render` needs positions only)
};

/// "a,b,c" → {"a", "b", "c"} (empty: none).
std::vector<std::string> split_list(const std::string& s);
/// An integer option value, or InputError naming the option.
int parse_int(const std::string& s, const char* opt);

/// Which reader the input takes: "ours", "lammps" or "liggghts" (--format, else ours for a
/// directory or a .h5 file, lammps otherwise). A run directory becomes its snapshots.h5 in
/// `in.input`. Throws InputError naming the file for an unknown --format, a directory without
/// snapshots.h5, and the dump options (--species, --fixed-types, --contacts) given for our files.
std::string resolve_input_format(AnalysisInput& in);

/// Reads the input (a run directory stands for its snapshots.h5, and `in.input` is set to it),
/// then applies --box and --periodic. Without --from, a run of ours starts its window at the shear
/// start recorded in phases.json beside snapshots.h5 (`in.from` is set to it; one line on stderr). Without --box, a run
/// of ours takes its box from the config.toml beside it, and, for the circular split-bottom cell, R_i and R_o into
/// `annulus` (when given and still empty). Throws InputError naming the option or file.
analysis::Dataset load_analysis_input(AnalysisInput& in, std::vector<double>* annulus = nullptr);

}  // namespace demix::app
