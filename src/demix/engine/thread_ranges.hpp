#pragma once
// The engine's thread schedule: which thread computes which particles, and how the reactions it
// computes for another thread's particles reach them (internal to the engine).
//
// With T > 1 threads the owned particles are cut into T contiguous ranges of equal cost (one unit
// per list entry and one per particle, from the list alone). Range r computes the pairs of its
// particles (half list, j > i) and writes their forces directly; the reaction on a particle of a
// higher range is kept in r's spill list. Invariant: range r finishes its pair loop, publishes
// its flag (release), and a higher range adds r's spills only after it has seen that flag
// (acquire), in range order — a fixed summation order for a given T, so the results do not depend
// on timing or on which OpenMP thread runs which range. Of a range, only [begin, spill_end) can
// receive spills (they are partners of lower ranges); the rest is complete after its own pair loop
// and gets walls, gravity and the kick while the lower ranges may still be in theirs.
//
// A shorter OpenMP team than T (OMP_THREAD_LIMIT, OMP_DYNAMIC, a step inside a parallel region)
// runs range r on thread r mod team, in increasing r: same work, same order, same bits, slower.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "demix/boundary/periodic.hpp"
#include "demix/core/vec3.hpp"
#include "demix/neighbor/verlet_list.hpp"

namespace demix::detail {

/// A reaction force and torque computed by a lower range for particle j of a higher one.
struct Spill {
  std::size_t j;
  Vec3 force, torque;
};

class ThreadRanges {
 public:
  /// T ranges (T ≥ 1) over n owned particles; no list yet.
  void reset(int threads, std::size_t n);
  /// After a list build: ranges of equal cost, their spill ends and the ghosts grouped by the range
  /// of their owner; and the prefetch distance of the pair loop.
  void split(const NeighborList& list, const std::vector<GhostLink>& ghosts, std::size_t n);

  int count() const { return threads_; }
  std::size_t begin(std::size_t r) const { return range_begin_[r]; }
  std::size_t end(std::size_t r) const { return range_begin_[r + 1]; }
  /// Particles [begin(r), spill_end(r)) may receive spills of lower ranges.
  std::size_t spill_end(std::size_t r) const { return spill_end_[r]; }
  std::vector<Spill>& spills(std::size_t r) { return thread_spill_[r]; }
  const std::vector<Spill>& spills(std::size_t r) const { return thread_spill_[r]; }
  /// Ghosts whose owner is in range r: ghost_order()[ghost_begin(r) … ghost_begin(r + 1)).
  const std::uint32_t* ghost_order() const { return ghost_order_.data(); }
  std::uint32_t ghost_begin(std::size_t r) const { return ghost_begin_[r]; }
  /// How far ahead of the sweep the pair loop prefetches (particles): twice the mean reach of a
  /// particle's owned partners.
  std::size_t lookahead() const { return lookahead_; }

  /// Range r has finished the pair loop and spill list of force evaluation `epoch`.
  void publish(std::size_t r, std::int64_t epoch);
  /// Waits until every range below r has published `epoch` (spins briefly, then yields).
  void wait_for_lower(std::size_t r, std::int64_t epoch);

  /// The team size a parallel region found (called by its thread 0). Written only when it
  /// changes: the other threads read this object's members throughout the region, and a store
  /// every region would move its cache line away from them.
  void observe_team(int team) {
    if (team != team_seen_) team_seen_ = team;
  }
  int team_seen() const { return team_seen_; }
  /// Once per run, the warning about a team shorter than the ranges; otherwise nothing.
  std::optional<std::string> short_team_warning();

  std::size_t memory_bytes() const;

 private:
  void measure_lookahead(const NeighborList& list, std::size_t n);

  int threads_ = 1;
  std::vector<std::size_t> range_begin_, spill_end_;
  std::vector<std::vector<Spill>> thread_spill_;
  /// Per range, on its own 128-byte stretch: the last force evaluation it has published.
  static constexpr std::size_t kFlagStride = 16;
  std::vector<std::int64_t> pairs_done_;
  std::vector<std::uint32_t> ghost_order_, ghost_begin_, ghost_fill_;
  std::size_t lookahead_ = 0;
  int team_seen_ = 1;
  bool short_team_noted_ = false;
};

}  // namespace demix::detail
