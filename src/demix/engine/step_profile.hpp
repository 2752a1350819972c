#pragma once
// Where the time of a velocity-Verlet step goes, per thread (Simulation::profile = true).
//
// A step has two parallel regions: the drift (half kick, drift, prescribed motion, rebuild check)
// and the force region (ghost refresh, pair loop, spilled reactions, walls + gravity + half kick),
// with a rebuild between them when the lists expire (rebuild_check.hpp). Each thread's time in a
// phase is split into work (its own share) and wait (at the barrier that closes the phase, for
// the slowest thread), and the time from the master's fork to a thread's first instruction in a
// region is its wake-up. The rebuild runs on the master with parallel loops inside; its parts are
// timed on the master (wall seconds). Reading the clock costs about 20 ns, a few times per step
// per thread: the profile does not change the timings it reports, and never the results.
#include <omp.h>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace demix {

struct StepProfile {
  enum Phase : int { drift, ghosts, pairs, spills, walls_kick, n_phases };
  static constexpr std::array<const char*, n_phases> phase_names{"drift", "ghost_refresh", "pairs", "spills",
                                                                 "walls_gravity_kick"};
  enum RebuildPart : int { wrap, keep_springs, sort, make_ghosts, neighbor_list, wall_list, hand_over, n_parts };
  static constexpr std::array<const char*, n_parts> part_names{
      "wrap", "keep_springs", "sort", "make_ghosts", "neighbor_list", "wall_list", "hand_over"};
  int threads = 0;
  std::int64_t steps = 0, rebuilds = 0;
  std::vector<std::array<double, n_phases>> work, wait;  ///< [thread][phase], s
  std::vector<double> wake;                              ///< [thread]: fork to first instruction, s
  std::array<double, n_parts> rebuild{};                 ///< s, on the master

  void reset(int t) {
    threads = t;
    steps = rebuilds = 0;
    work.assign(static_cast<std::size_t>(t), {});
    wait.assign(static_cast<std::size_t>(t), {});
    wake.assign(static_cast<std::size_t>(t), 0.0);
    rebuild = {};
  }
};

/// Times one thread's phases in a parallel region, as a compile-time policy: PhaseTimer<false>
/// reads no clock and stores nothing (only the waits themselves run), so that the profiled and
/// the plain force region are the same code.
template <bool On>
class PhaseTimer {
 public:
  /// Starts phase `first` of thread t in a region forked at `fork` (its wake-up is recorded).
  PhaseTimer(StepProfile& p, std::size_t t, double fork, StepProfile::Phase first) : prof_(p), t_(t), phase_(first) {
    if constexpr (On) {
      mark_ = omp_get_wtime();
      prof_.wake[t_] += mark_ - fork;
    }
  }
  /// The region's fork time (0 without a profile: no clock is read).
  static double fork_time() { return On ? omp_get_wtime() : 0.0; }
  /// Closes the current phase: its work up to now, then wait() (a barrier, the lower ranges'
  /// flags; returns whether it waited), timed as the phase's wait; then phase `next` begins.
  template <class Wait>
  void close(StepProfile::Phase next, Wait&& wait) {
    if constexpr (On) {
      const double done = omp_get_wtime();
      prof_.work[t_][phase_] += done - mark_;
      mark_ = done;
    }
    if (wait()) {
      if constexpr (On) {
        const double left = omp_get_wtime();
        prof_.wait[t_][phase_] += left - mark_;
        mark_ = left;
      }
    }
    phase_ = next;
  }
  void close(StepProfile::Phase next) {
    close(next, [] { return false; });
  }
  void begin(StepProfile::Phase p) { phase_ = p; }
  /// When the thread finished its last phase.
  double last_mark() const { return mark_; }

 private:
  StepProfile& prof_;
  std::size_t t_;
  StepProfile::Phase phase_;
  double mark_ = 0.0;
};

}  // namespace demix
