#pragma once
// Filling protocol of the split-bottom cells [§2.5]: the poured mixture settles under gravity with
// every prescribed motion held at rest; once the kinetic energy per flowing particle has fallen
// below a criterion, the motions start (their start times are shifted to the settle time).
#include <cstdint>
#include <functional>
#include <vector>

#include "demix/engine/simulation.hpp"

namespace demix {

struct SettleSpec {
  double kinetic_energy =
      1e-10;               ///< settled when the translational kinetic energy per flowing particle is below this, J
  double min_time = 0.05;  ///< never settled before this much settling time (the pour must fall first), s
  double max_time = 10.0;  ///< not settled by then: SimulationError, s
  double check_interval = 0.005;  ///< the criterion is tested every this much simulated time, s
};

struct SettleResult {
  double time = 0.0;                         ///< simulated time at which the fill was settled (motions start), s
  std::int64_t steps = 0;                    ///< steps taken while settling
  double kinetic_energy_per_particle = 0.0;  ///< at the settle time, J
};

/// The settling phase as a resumable state machine (the runner checkpoints in the middle of it):
/// hold() puts every motion at rest, the criterion is tested at every due() step counted from
/// the settle start, and release() starts the motions at the settle time.
class Settler {
 public:
  Settler(const SettleSpec& spec, double start_time, std::int64_t start_step, double dt);
  /// Holds every motion of `sim` at rest (remembering its configured start time).
  void hold(Simulation& sim);
  /// Whether the criterion is tested at the current step.
  bool due(const Simulation& sim) const;
  /// Tests the criterion; true when settled. Throws SimulationError once max_time has passed.
  bool settled(const Simulation& sim, SettleResult& r) const;
  /// Starts the motions at `settle_time` (plus their configured start times).
  void release(Simulation& sim, double settle_time) const;
  std::int64_t check_steps() const { return every_; }
  std::int64_t start_step() const { return s0_; }
  double start_time() const { return t0_; }

 private:
  SettleSpec spec_;
  double t0_;
  std::int64_t s0_, every_;
  std::vector<double> configured_start_;
};

/// Steps `sim` (set up or not) until settled, then starts the motions at the settle time.
/// `on_check` is called at every test of the criterion (e.g. to write a thermo row).
/// Throws SimulationError when the fill has not settled within max_time.
SettleResult settle(Simulation& sim, const SettleSpec& spec,
                    const std::function<void(const Simulation&)>& on_check = {});

/// Translational kinetic energy per flowing (free) particle, J (0 without flowing particles).
double kinetic_energy_per_particle(const Simulation& sim);

}  // namespace demix
