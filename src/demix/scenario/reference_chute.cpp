#include "demix/scenario/reference_chute.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "demix/contact/presets.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"

namespace demix {

ReferenceChute build_reference_chute(System& sys, EngineOptions& opt, long flowing, std::uint64_t seed, bool place) {
  Preset preset = make_preset("glass-soft");
  sys.model = preset.model;
  opt.dt = 1e-5;
  ChuteSpec spec;
  spec.seed = seed;
  const double standard = 8080.0;
  spec.depth_x = 0.040 * std::max(1.0, static_cast<double>(flowing) / standard);
  spec.solids_fraction = 0.60;
  if (flowing != 8080) spec.particle_count = flowing;
  spec.place_particles = place;
  ReferenceChute r;
  r.info = build_chute(spec, sys, preset.wall_material);
  return r;
}

void write_lammps_workload(const Simulation& sim, int rough_species, const std::string& dir, long steps, double skin) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const Particles& p = sim.particles();
  const Domain& d = sim.domain();
  const Material& glass_m = sim.model().materials.at(0);
  // Both files are written whole or not at all (a killed benchmark leaves no half deck).
  fmt::memory_buffer out;
  auto put = std::back_inserter(out);
  fmt::format_to(put, "demix reference chute: {} particles\n\n{} atoms\n3 atom types\n\n", p.n_owned, p.n_owned);
  fmt::format_to(put, "{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\n", d.lo.x, d.hi.x,
                 d.lo.y, d.hi.y, d.lo.z, d.hi.z);
  fmt::format_to(put, "Atoms # sphere\n\n");
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const int type = p.species[i] == rough_species ? 3 : p.species[i] + 1;
    const double vol = 4.0 / 3.0 * 3.14159265358979323846 * p.radius[i] * p.radius[i] * p.radius[i];
    fmt::format_to(put, "{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i] + 1, type, 2 * p.radius[i],
                   p.mass[i] / vol, p.pos[i].x, p.pos[i].y, p.pos[i].z);
  }
  fmt::format_to(put, "\nVelocities\n\n");
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    fmt::format_to(put, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i] + 1, p.vel[i].x, p.vel[i].y,
                   p.vel[i].z, p.omega[i].x, p.omega[i].y, p.omega[i].z);
  }
  write_file_atomically((fs::path(dir) / "chute.data").string(), fmt::to_string(out));
  const double E = glass_m.youngs_modulus, nu = glass_m.poisson_ratio, e = glass_m.restitution, mu = glass_m.friction;
  const std::string model =
      fmt::format("hertz/material {:.6g} {:.6g} {:.6g} tangential mindlin NULL 1.0 {:.6g} damping tsuji", E, e, nu, mu);
  const std::string deck = fmt::format(
      "# Reference chute workload (shared/bench/WORKLOAD.md), written by demix.\n"
      "units si\natom_style sphere\natom_modify map array\nboundary p f p\ncomm_modify vel yes\n"
      "newton off\nread_data chute.data\n"
      "group flowing type 1 2\ngroup rough type 3\n"
      "pair_style granular\npair_coeff * * {}\n"
      "neighbor {:.6g} bin\nneigh_modify delay 0 every 1 check yes exclude type 3 3\n"
      "fix frz rough freeze\n"
      "fix walls flowing wall/gran granular {} yplane {:.17g} {:.17g}\n"
      "fix grav flowing gravity 9.81 vector 0 0 -1\n"
      "fix integ flowing nve/sphere\n"
      "compute vz flowing reduce ave vz\n"
      "timestep {:.6g}\nthermo_style custom step atoms ke c_vz\nthermo {}\nrun {}\n",
      model, skin, model, d.lo.y, d.hi.y, sim.dt(), std::max(1L, steps / 4), steps);
  write_file_atomically((fs::path(dir) / "in.chute").string(), deck);
}

void replicate_along_x(Particles& p, double length_x, int copies) {
  const std::size_t n0 = p.n_owned;
  std::int64_t stride = 0;
  for (std::size_t i = 0; i < n0; ++i) stride = std::max(stride, p.id[i] + 1);
  p.reserve(n0 * static_cast<std::size_t>(std::max(1, copies)));
  for (int c = 1; c < copies; ++c) {
    const Vec3 shift{c * length_x, 0.0, 0.0};
    for (std::size_t i = 0; i < n0; ++i) {
      p.add(p.id[i] + c * stride, p.species[i], p.radius[i], p.mass[i], p.pos[i] + shift, p.vel[i], p.omega[i],
            p.motion[i]);
    }
  }
}

long peak_rss_bytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6)) * 1024;
  }
  return 0;
}

}  // namespace demix

namespace demix {

namespace {
constexpr char kStateMagic[8] = {'d', 'e', 'm', 'i', 'x', 's', 't', '1'};
}

void save_particle_state(const Particles& p, double time, const std::string& path) {
  std::ostringstream f(std::ios::binary);
  {
    const std::uint64_t n = p.n_owned;
    f.write(kStateMagic, sizeof kStateMagic);
    f.write(reinterpret_cast<const char*>(&n), sizeof n);
    f.write(reinterpret_cast<const char*>(&time), sizeof time);
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      const std::int64_t rec_i[3] = {p.id[i], p.species[i], p.motion[i]};
      const double rec_d[11] = {p.radius[i], p.mass[i],  p.pos[i].x,   p.pos[i].y,   p.pos[i].z,  p.vel[i].x,
                                p.vel[i].y,  p.vel[i].z, p.omega[i].x, p.omega[i].y, p.omega[i].z};
      f.write(reinterpret_cast<const char*>(rec_i), sizeof rec_i);
      f.write(reinterpret_cast<const char*>(rec_d), sizeof rec_d);
    }
  }
  write_file_atomically(path, f.view());
}

double load_particle_state(Particles& p, const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(fmt::format("cannot read state file '{}'", path));
  char magic[8];
  std::uint64_t n = 0;
  double time = 0.0;
  f.read(magic, sizeof magic);
  f.read(reinterpret_cast<char*>(&n), sizeof n);
  f.read(reinterpret_cast<char*>(&time), sizeof time);
  if (!f || !std::equal(magic, magic + 8, kStateMagic)) {
    throw InputError(fmt::format("'{}' is not a demix particle state file", path));
  }
  for (std::uint64_t k = 0; k < n; ++k) {
    std::int64_t rec_i[3];
    double d[11];
    f.read(reinterpret_cast<char*>(rec_i), sizeof rec_i);
    f.read(reinterpret_cast<char*>(d), sizeof d);
    if (!f) throw InputError(fmt::format("state file '{}' is truncated at particle {} of {}", path, k, n));
    p.add(rec_i[0], static_cast<int>(rec_i[1]), d[0], d[1], {d[2], d[3], d[4]}, {d[5], d[6], d[7]}, {d[8], d[9], d[10]},
          static_cast<int>(rec_i[2]));
  }
  return time;
}

}  // namespace demix
