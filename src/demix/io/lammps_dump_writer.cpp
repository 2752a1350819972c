#include "demix/io/lammps_dump_writer.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"

namespace demix {

namespace fs = std::filesystem;

LammpsDumpWriter::LammpsDumpWriter(const std::string& dir, const Domain& domain) : dir_(dir), domain_(domain) {
  fs::create_directories(fs::path(dir) / "dump");
}

LammpsDumpWriter::LammpsDumpWriter(LammpsDumpWriter&& o) noexcept
    : dir_(std::move(o.dir_)), domain_(o.domain_), file_(o.file_), tmp_(std::move(o.tmp_)), segments_(o.segments_) {
  o.file_ = nullptr;
}

LammpsDumpWriter LammpsDumpWriter::resume(const std::string& dir, const Domain& domain, int segments) {
  LammpsDumpWriter w(dir, domain);
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "dump")) {
    const std::string name = e.path().filename().string();
    int k = -1;
    if (name.ends_with(".tmp") || std::sscanf(name.c_str(), "part-%d.lammpstrj", &k) != 1 || k >= segments) {
      fs::remove(e.path());
    }
  }
  for (int k = 0; k < segments; ++k) {
    if (!fs::exists(w.segment_path(k))) {
      throw InputError(fmt::format("{}: dump segment missing; cannot resume", w.segment_path(k)));
    }
  }
  w.segments_ = segments;
  return w;
}

LammpsDumpWriter::~LammpsDumpWriter() {
  if (file_) std::fclose(file_);  // abandoned: leaves the .tmp segment
}

std::string LammpsDumpWriter::segment_path(int k) const {
  return (fs::path(dir_) / "dump" / fmt::format("part-{:05d}.lammpstrj", k)).string();
}

void LammpsDumpWriter::write(const Particles& p, long long step) {
  if (!file_) {
    tmp_ = temp_path_for(segment_path(segments_)).string();
    file_ = std::fopen(tmp_.c_str(), "w");
    if (!file_) throw FileError(fmt::format("cannot write '{}': {}", tmp_, std::strerror(errno)));
  }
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
}

void LammpsDumpWriter::publish() {
  if (!file_) return;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw SimulationError(fmt::format("writing '{}' failed (disk full?)", tmp_));
  demix::publish(tmp_, segment_path(segments_));
  ++segments_;
}

}  // namespace demix
