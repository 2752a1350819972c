#include "demix/io/lammps_dump_writer.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>

#include "demix/core/error.hpp"

namespace demix {

namespace fs = std::filesystem;

LammpsDumpWriter::LammpsDumpWriter(const std::string& dir, const Domain& domain) : dir_(dir), domain_(domain) {
  const fs::path tmp = fs::path(dir) / "dump.lammpstrj.tmp";
  file_ = std::fopen(tmp.c_str(), "w");
  if (!file_) throw InputError(fmt::format("cannot write '{}'", tmp.string()));
}

LammpsDumpWriter::~LammpsDumpWriter() {
  if (file_) std::fclose(file_);  // abandoned: leaves the .tmp file
}

void LammpsDumpWriter::write(const Particles& p, long long step) {
  const std::size_t n = p.n_owned;
  Vec3 lo = domain_.lo, hi = domain_.hi;
  for (int k = 0; k < 3; ++k) {
    if (domain_.periodic[k] && !domain_.has_sector()) continue;
    for (std::size_t i = 0; i < n; ++i) {
      lo[k] = std::min(lo[k], p.pos[i][k] - p.radius[i]);
      hi[k] = std::max(hi[k], p.pos[i][k] + p.radius[i]);
    }
  }
  const bool sector = domain_.has_sector();
  auto flag = [&](int k) { return domain_.periodic[k] && !sector ? "pp" : "ff"; };
  fmt::print(file_, "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS {} {} {}\n", step, n, flag(0),
             flag(1), flag(2));
  for (int k = 0; k < 3; ++k) fmt::print(file_, "{:.17g} {:.17g}\n", lo[k], hi[k]);
  fmt::print(file_, "ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz motion\n");
  for (std::size_t i = 0; i < n; ++i) {
    fmt::print(file_, "{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {}\n",
               p.id[i], p.species[i] + 1, p.radius[i], p.pos[i].x, p.pos[i].y, p.pos[i].z, p.vel[i].x, p.vel[i].y,
               p.vel[i].z, p.omega[i].x, p.omega[i].y, p.omega[i].z, p.motion[i]);
  }
  std::fflush(file_);
}

void LammpsDumpWriter::close() {
  if (!file_) return;
  std::fclose(file_);
  file_ = nullptr;
  fs::rename(fs::path(dir_) / "dump.lammpstrj.tmp", fs::path(dir_) / "dump.lammpstrj");
}

}  // namespace demix
