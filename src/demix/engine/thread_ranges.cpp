#include "demix/engine/thread_ranges.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <atomic>
#include <thread>

#include "demix/core/buffers.hpp"

namespace demix::detail {

namespace {

/// Spins of a point-to-point wait before it yields the core (a pause is tens of cycles).
constexpr int kSpinsBeforeYield = 2000;

/// Tells the core that this is a spin-wait loop (x86: pause; elsewhere nothing).
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

void ThreadRanges::reset(int threads, std::size_t n) {
  threads_ = threads;
  const auto T = static_cast<std::size_t>(threads);
  thread_spill_.assign(threads > 1 ? T : 0, {});
  for (auto& s : thread_spill_) s.reserve(n / 4 + 1024);  // pairs across range boundaries: far fewer
  range_begin_.assign(T + 1, 0);
  range_begin_[T] = n;
  spill_end_.assign(T, 0);
  pairs_done_.assign(T * kFlagStride, 0);
  ghost_order_.clear();
  ghost_begin_.assign(T + 1, 0);
}

void ThreadRanges::split(const NeighborList& list, const std::vector<GhostLink>& ghosts, std::size_t n) {
  // Contiguous ranges of owned particles of equal cost, from the list alone (so that they, and the
  // summation order of the spills, depend on nothing else). The cost of particles [0, i) is
  // first[i] + i: one unit per list entry (pair loop) and one per particle (drift, gravity, kick),
  // their measured costs on one thread being about equal (11 and 13 ns in the chute).
  const auto T = static_cast<std::size_t>(threads_);
  const std::uint32_t* first = list.first.data();
  const std::uint64_t total = std::uint64_t{first[n]} + n;
  range_begin_[0] = 0;
  range_begin_[T] = n;
  for (std::size_t t = 1; t < T; ++t) {
    const std::uint64_t target = total * t / T;
    std::size_t lo = 0, hi = n;  // the first i with first[i] + i >= target
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (std::uint64_t{first[mid]} + mid < target) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    range_begin_[t] = lo;
  }
  auto range_of = [&](std::size_t i) {
    return static_cast<std::size_t>(
        std::upper_bound(range_begin_.begin() + 1, range_begin_.begin() + static_cast<long>(T), i) -
        (range_begin_.begin() + 1));
  };
  // The particles of each range that lower ranges list as partners (they receive spills).
  const std::uint32_t* other = list.other.data();
  for (std::size_t t = 0; t < T; ++t) spill_end_[t] = range_begin_[t];
  for (std::size_t t = 0; t + 1 < T; ++t) {
    const std::size_t higher = range_begin_[t + 1];
    for (std::uint32_t k = first[range_begin_[t]]; k < first[higher]; ++k) {
      const std::size_t j = other[k];
      if (j >= higher && j < n) spill_end_[range_of(j)] = std::max(spill_end_[range_of(j)], j + 1);
    }
  }
  // Ghosts grouped by the range of their owner, in ghost order (a stable counting sort).
  const std::size_t ng = ghosts.size();
  ghost_begin_.assign(T + 1, 0);
  reserve_with_headroom(ghost_order_, ng);
  ghost_order_.resize(ng);
  for (std::size_t g = 0; g < ng; ++g) ++ghost_begin_[range_of(ghosts[g].owner) + 1];
  for (std::size_t t = 0; t < T; ++t) ghost_begin_[t + 1] += ghost_begin_[t];
  ghost_fill_.assign(ghost_begin_.begin(), ghost_begin_.end() - 1);
  for (std::size_t g = 0; g < ng; ++g)
    ghost_order_[ghost_fill_[range_of(ghosts[g].owner)]++] = static_cast<std::uint32_t>(g);
  measure_lookahead(list, n);
}

void ThreadRanges::measure_lookahead(const NeighborList& list, std::size_t n) {
  // How far ahead of the sweep over i its owned partners lie: twice the mean over particles of
  // the largest j − i, so that most partners' data has been fetched when the sweep first meets
  // them (at 1 M particles: the mean, 476, gave 122–125 ns per particle-step, twice it 96–106,
  // three times 100–112).
  const std::uint32_t* first = list.first.data();
  const std::uint32_t* other = list.other.data();
  std::uint64_t reach = 0, counted = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t far = 0;
    for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) far = other[k] < n ? std::max(far, other[k]) : far;
    if (far > i) {
      reach += far - i;
      ++counted;
    }
  }
  lookahead_ = counted > 0 ? static_cast<std::size_t>(2 * reach / counted) : 0;
}

void ThreadRanges::publish(std::size_t r, std::int64_t epoch) {
  std::atomic_ref<std::int64_t>(pairs_done_[r * kFlagStride]).store(epoch, std::memory_order_release);
}

void ThreadRanges::wait_for_lower(std::size_t r, std::int64_t epoch) {
  for (std::size_t u = 0; u < r; ++u) {
    std::atomic_ref<std::int64_t> done(pairs_done_[u * kFlagStride]);
    for (int spins = 0; done.load(std::memory_order_acquire) != epoch; ++spins) {
      // Spin briefly (waits are microseconds), then give the core away: with more threads than
      // free cores the thread we wait for may need it.
      if (spins < kSpinsBeforeYield) {
        cpu_relax();
      } else {
        std::this_thread::yield();
      }
    }
  }
}

std::optional<std::string> ThreadRanges::short_team_warning() {
  if (team_seen_ >= threads_ || short_team_noted_) return std::nullopt;
  short_team_noted_ = true;
  return fmt::format(
      "warning: the OpenMP team has {} thread(s), fewer than the {} this run was set up for "
      "(OMP_THREAD_LIMIT, OMP_DYNAMIC, or a step called inside a parallel region); each thread "
      "takes several particle ranges: the results are unchanged, the steps are slower",
      team_seen_, threads_);
}

std::size_t ThreadRanges::memory_bytes() const {
  std::size_t b = held(range_begin_) + held(spill_end_) + held(pairs_done_) + held(ghost_order_) + held(ghost_begin_) +
                  held(ghost_fill_);
  for (const auto& s : thread_spill_) b += held(s);
  return b;
}

}  // namespace demix::detail
