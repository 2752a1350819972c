#pragma once
// Filling protocol of the split-bottom cells [§2.5]: the poured mixture settles under gravity with
// every prescribed motion held at rest; once the kinetic energy per flowing particle has fallen
// below a criterion, the motions start (their start times are shifted to the settle time).
#include <cstdint>
#include <functional>

#include "demix/engine/simulation.hpp"

namespace demix {

struct SettleSpec {
  double kinetic_energy = 1e-10;  ///< settled when the translational kinetic energy per flowing particle is below this, J
  double min_time = 0.05;         ///< never settled before this much settling time (the pour must fall first), s
  double max_time = 10.0;         ///< not settled by then: SimulationError, s
  double check_interval = 0.005;  ///< the criterion is tested every this much simulated time, s
};

struct SettleResult {
  double time = 0.0;                   ///< simulated time at which the fill was settled (motions start), s
  std::int64_t steps = 0;              ///< steps taken while settling
  double kinetic_energy_per_particle = 0.0;  ///< at the settle time, J
};

/// Steps `sim` (set up or not) until settled, then starts the motions at the settle time.
/// `on_check` is called at every test of the criterion (e.g. to write a thermo row).
/// Throws SimulationError when the fill has not settled within max_time.
SettleResult settle(Simulation& sim, const SettleSpec& spec,
                    const std::function<void(const Simulation&)>& on_check = {});

/// Translational kinetic energy per flowing (free) particle, J (0 without flowing particles).
double kinetic_energy_per_particle(const Simulation& sim);

}  // namespace demix
