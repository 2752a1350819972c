#include "demix/scenario/filling.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "demix/core/error.hpp"

namespace demix {

double kinetic_energy_per_particle(const Simulation& sim) {
  std::size_t n = 0;
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.n_owned; ++i) n += p.is_free(i);
  return n > 0 ? sim.kinetic_energy() / static_cast<double>(n) : 0.0;
}

Settler::Settler(const SettleSpec& spec, double start_time, std::int64_t start_step, double dt)
    : spec_(spec),
      t0_(start_time),
      s0_(start_step),
      every_(std::max<std::int64_t>(1, std::llround(spec.check_interval / dt))) {
  if (!(spec.kinetic_energy > 0.0) || !(spec.check_interval > 0.0) || !(spec.max_time >= spec.min_time)) {
    throw InputError(
        fmt::format("settling: criterion {} J, check interval {} s, times {}..{} s are invalid; allowed: "
                    "criterion > 0, interval > 0, max_time >= min_time",
                    spec.kinetic_energy, spec.check_interval, spec.min_time, spec.max_time));
  }
}

void Settler::hold(Simulation& sim) {
  configured_start_.resize(sim.motions().size());
  for (std::size_t k = 0; k < sim.motions().size(); ++k) {
    configured_start_[k] = sim.motions()[k].start_time;
    sim.schedule_motion_start(k, std::numeric_limits<double>::infinity());
  }
}

bool Settler::due(const Simulation& sim) const {
  const std::int64_t n = sim.step_count() - s0_;
  return n > 0 && n % every_ == 0;
}

bool Settler::settled(const Simulation& sim, SettleResult& r) const {
  r.kinetic_energy_per_particle = kinetic_energy_per_particle(sim);
  r.time = sim.time();
  r.steps = sim.step_count() - s0_;
  const double elapsed = sim.time() - t0_;
  if (elapsed >= spec_.min_time && r.kinetic_energy_per_particle < spec_.kinetic_energy) return true;
  if (elapsed >= spec_.max_time) {
    throw SimulationError(fmt::format(
        "the fill did not settle within {:g} s: the kinetic energy per particle is still {:.3g} J (criterion "
        "{:.3g} J) at t = {:.6g} s; likely cause: too little damping or a criterion below the noise of the "
        "packing; raise filling.max_time or filling.kinetic_energy",
        spec_.max_time, r.kinetic_energy_per_particle, spec_.kinetic_energy, sim.time()));
  }
  return false;
}

void Settler::release(Simulation& sim, double settle_time) const {
  for (std::size_t k = 0; k < sim.motions().size() && k < configured_start_.size(); ++k) {
    sim.schedule_motion_start(k, settle_time + configured_start_[k]);
  }
}

SettleResult settle(Simulation& sim, const SettleSpec& spec, const std::function<void(const Simulation&)>& on_check) {
  Settler settler(spec, sim.time(), sim.step_count(), sim.dt());
  settler.hold(sim);
  SettleResult r;
  for (;;) {
    sim.run(settler.check_steps());
    bool done = false;
    try {
      done = settler.settled(sim, r);
    } catch (const SimulationError&) {
      settler.release(sim, 0.0);  // the configured start times
      throw;
    }
    if (on_check) on_check(sim);
    if (done) break;
  }
  settler.release(sim, r.time);
  return r;
}

}  // namespace demix
