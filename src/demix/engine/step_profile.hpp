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
#include <array>
#include <cstdint>
#include <vector>

namespace demix {

struct StepProfile {
  enum Phase : int { drift, ghosts, pairs, spills, walls_kick, n_phases };
  static constexpr std::array<const char*, n_phases> phase_names{"drift", "ghost_refresh", "pairs", "spills",
                                                                 "walls_gravity_kick"};
  enum RebuildPart : int { wrap, keep_springs, sort, make_ghosts, neighbor_list, wall_list, hand_over, n_parts };
  static constexpr std::array<const char*, n_parts> part_names{"wrap",          "keep_springs", "sort",
                                                               "make_ghosts",   "neighbor_list", "wall_list",
                                                               "hand_over"};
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

}  // namespace demix
