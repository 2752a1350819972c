#include "demix/run/health.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <string>

#include "demix/core/error.hpp"

namespace demix {

Thermo measure(const Simulation& sim) {
  Thermo t{sim.kinetic_energy(), sim.rotational_energy(), {}, 0, 0.0, 0.0};
  const Particles& p = sim.particles();
  double mass = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (!p.is_free(i)) continue;
    t.mean_velocity += p.mass[i] * p.vel[i];
    mass += p.mass[i];
  }
  if (mass > 0.0) t.mean_velocity = t.mean_velocity / mass;
  for (const ContactRecord& c : sim.contacts()) {
    // A pair through a periodic image is listed by both owners: counted once.
    t.contacts += c.id_j < 0 || c.j < p.n_owned || c.id_i < c.id_j;
    t.max_overlap = std::max(t.max_overlap, c.overlap);
    const double r = c.id_j < 0 ? p.radius[c.i] : std::min(p.radius[c.i], p.radius[c.j]);
    t.max_overlap_rel = std::max(t.max_overlap_rel, c.overlap / r);
  }
  return t;
}

namespace {

[[noreturn]] void escaped(const Simulation& sim, std::size_t i, const std::string& where) {
  throw SimulationError(fmt::format(
      "particle {} left the domain at t = {:.6g} s ({}); likely cause: it passed through a wall because the "
      "time step is too large for its speed",
      sim.particles().id[i], sim.time(), where));
}

}  // namespace

void check_health(const Simulation& sim, const Thermo& th, double max_fraction) {
  const Particles& p = sim.particles();
  const Domain& d = sim.domain();
  // A periodic sector about z: the box (the annulus's bounding square) gives the outer radius.
  const double r_max = std::max({std::abs(d.lo.x), std::abs(d.hi.x), std::abs(d.lo.y), std::abs(d.hi.y)});
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const Vec3& x = p.pos[i];
    const Vec3& v = p.vel[i];
    if (!std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z)) {
      throw SimulationError(
          fmt::format("particle {} has a non-finite position or velocity at t = {:.6g} s; likely cause: a time "
                      "step too large for the contact stiffness, or a wall placed inside the particles",
                      p.id[i], sim.time()));
    }
    if (d.has_sector()) {
      const double r = std::hypot(x.x, x.y);
      if (r > 1.5 * r_max) escaped(sim, i, fmt::format("r = {:.6g} m, outer bound {:.6g} m", r, r_max));
    }
    for (int k = 0; k < 3; ++k) {
      if (d.periodic[k] || (d.has_sector() && k < 2)) continue;
      const double margin = 0.5 * (d.hi[k] - d.lo[k]);
      if (x[k] < d.lo[k] - margin || x[k] > d.hi[k] + margin) {
        escaped(sim, i, fmt::format("{} = {:.6g} m, box {:.6g}..{:.6g} m", "xyz"[k], x[k], d.lo[k], d.hi[k]));
      }
    }
  }
  if (th.max_overlap_rel > max_fraction) {
    throw SimulationError(
        fmt::format("an overlap reached {:.3g} of a radius at t = {:.6g} s (limit {:.3g}); likely cause: a time step "
                    "too large or particles created overlapping",
                    th.max_overlap_rel, sim.time(), max_fraction));
  }
}

}  // namespace demix
