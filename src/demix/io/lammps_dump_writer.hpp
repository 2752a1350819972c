#pragma once
// LAMMPS-style text dumps (`dump custom` layout), which OVITO and LAMMPS tools read:
//   ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz motion
// with type = species index + 1. Like the snapshots, the frames go into segment files
// DIR/dump/part-NNNNN.lammpstrj, each written as part-NNNNN.lammpstrj.<pid>-<n>.tmp and renamed into place
// when published (at each checkpoint and at the end), so that no dump under its final name is
// ever half written. OVITO opens the sequence with the pattern dump/part-*.lammpstrj.
#include <cstdio>
#include <string>

#include "demix/boundary/periodic.hpp"
#include "demix/core/particles.hpp"

namespace demix {

class LammpsDumpWriter {
 public:
  LammpsDumpWriter(const std::string& dir, const Domain& domain);
  /// Continues after a restart: keeps the first `segments` published segments and deletes the
  /// later ones and any temporary file.
  static LammpsDumpWriter resume(const std::string& dir, const Domain& domain, int segments);
  ~LammpsDumpWriter();
  LammpsDumpWriter(LammpsDumpWriter&& other) noexcept;
  LammpsDumpWriter(const LammpsDumpWriter&) = delete;
  LammpsDumpWriter& operator=(const LammpsDumpWriter&) = delete;
  LammpsDumpWriter& operator=(LammpsDumpWriter&&) = delete;

  /// Appends a frame of the owned particles; the box is the domain's (non-periodic axes: the
  /// particles' extent, with the domain's bounds where they are set).
  void write(const Particles& p, long long step);
  /// Closes the open segment (if any) under its final name.
  void publish();
  void close() { publish(); }
  int segments() const { return segments_; }
  /// The path of segment k.
  std::string segment_path(int k) const;

 private:
  std::string dir_;
  Domain domain_;
  std::FILE* file_ = nullptr;
  std::string tmp_;  // temporary name of the open segment (core/atomic_file.hpp)
  int segments_ = 0;
};

}  // namespace demix
