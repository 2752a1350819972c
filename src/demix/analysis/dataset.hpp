#pragma once
// Particle data of one or more frames, whatever file it came from (our snapshots.h5, a LAMMPS or
// LIGGGHTS text dump), in SI units, with the contacts of each frame when the file has them.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix::analysis {

/// One contact, each physical contact once (docs/file-formats.md).
struct Contact {
  std::int64_t id_i = 0;
  std::int64_t id_j = 0;  ///< a wall contact has −1 − wall index
  Vec3 force;             ///< on i from j (normal + tangential), N
  Vec3 branch;            ///< x_j − x_i through the nearest image (walls: centre of i to the contact point), m
  Vec3 point;             ///< contact point, m
};

struct Frame {
  double time = 0.0;  ///< s (LAMMPS dumps: step × --dt when given, else the step)
  std::int64_t step = 0;
  std::vector<std::int64_t> id;
  std::vector<int> species;  ///< index into Dataset::species_names
  std::vector<int> motion;   ///< −1 free, ≥ 0 prescribed (rough wall, glued, frozen type)
  std::vector<double> radius;
  std::vector<Vec3> pos, vel, omega;
  bool has_contacts = false;
  std::vector<Contact> contacts;
  std::size_t size() const { return id.size(); }
};

/// Simulation box: bounds and which directions are periodic.
struct Box {
  bool known = false;
  Vec3 lo, hi;
  std::array<bool, 3> periodic{false, false, false};
  double sector_angle = 0.0;  ///< > 0: the data cover a periodic sector of this angle about z (rad)
  double length(int k) const { return hi[k] - lo[k]; }
};

struct Dataset {
  std::string source;  ///< file name, for messages
  std::vector<std::string> species_names;
  std::vector<Frame> frames;  ///< in time order
  Box box;
};

}  // namespace demix::analysis
