#pragma once
// LAMMPS-style text dumps (`dump custom` layout), which OVITO and LAMMPS tools read:
//   ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz motion
// with type = species index + 1. Written as DIR/dump.lammpstrj.tmp during the run and renamed
// into place by close().
#include <cstdio>
#include <string>

#include "demix/boundary/periodic.hpp"
#include "demix/core/particles.hpp"

namespace demix {

class LammpsDumpWriter {
 public:
  LammpsDumpWriter(const std::string& dir, const Domain& domain);
  ~LammpsDumpWriter();
  LammpsDumpWriter(const LammpsDumpWriter&) = delete;
  LammpsDumpWriter& operator=(const LammpsDumpWriter&) = delete;

  /// Appends a frame of the owned particles; the box is the domain's (non-periodic axes: the
  /// particles' extent, with the domain's bounds where they are set).
  void write(const Particles& p, long long step);
  void close();

 private:
  std::string dir_;
  Domain domain_;
  std::FILE* file_ = nullptr;
};

}  // namespace demix
