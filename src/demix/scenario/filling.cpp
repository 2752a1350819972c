#include "demix/scenario/filling.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <vector>

#include "demix/core/error.hpp"

namespace demix {

double kinetic_energy_per_particle(const Simulation& sim) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < sim.particles.n_owned; ++i) n += sim.particles.is_free(i);
  return n > 0 ? sim.kinetic_energy() / static_cast<double>(n) : 0.0;
}

SettleResult settle(Simulation& sim, const SettleSpec& spec, const std::function<void(const Simulation&)>& on_check) {
  if (!(spec.kinetic_energy > 0.0) || !(spec.check_interval > 0.0) || !(spec.max_time >= spec.min_time)) {
    throw InputError(fmt::format("settling: criterion {} J, check interval {} s, times {}..{} s are invalid; allowed: "
                                 "criterion > 0, interval > 0, max_time >= min_time",
                                 spec.kinetic_energy, spec.check_interval, spec.min_time, spec.max_time));
  }
  // Hold every motion at rest while the fill settles (the first step sets the system up if needed).
  std::vector<double> start(sim.motions.size());
  for (std::size_t k = 0; k < sim.motions.size(); ++k) {
    start[k] = sim.motions[k].start_time;
    sim.motions[k].start_time = std::numeric_limits<double>::infinity();
  }
  const double t0 = sim.time();
  const std::int64_t s0 = sim.step_count();
  const auto every = std::max<std::int64_t>(1, std::llround(spec.check_interval / sim.dt));
  SettleResult r;
  for (;;) {
    sim.run(every);
    r.kinetic_energy_per_particle = kinetic_energy_per_particle(sim);
    if (on_check) on_check(sim);
    const double elapsed = sim.time() - t0;
    if (elapsed >= spec.min_time && r.kinetic_energy_per_particle < spec.kinetic_energy) break;
    if (elapsed >= spec.max_time) {
      for (std::size_t k = 0; k < sim.motions.size(); ++k) sim.motions[k].start_time = start[k];
      throw SimulationError(fmt::format(
          "the fill did not settle within {:g} s: the kinetic energy per particle is still {:.3g} J (criterion "
          "{:.3g} J) at t = {:.6g} s; likely cause: too little damping or a criterion below the noise of the "
          "packing; raise filling.max_time or filling.kinetic_energy",
          spec.max_time, r.kinetic_energy_per_particle, spec.kinetic_energy, sim.time()));
    }
  }
  r.time = sim.time();
  r.steps = sim.step_count() - s0;
  for (std::size_t k = 0; k < sim.motions.size(); ++k) sim.motions[k].start_time = r.time + start[k];
  return r;
}

}  // namespace demix
