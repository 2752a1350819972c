#pragma once
// Verlet neighbour list built on a cell grid.
//
// Pairs (i, j) whose surface gap |x_i − x_j| − R_i − R_j is below the skin are listed once per
// owned particle i: for owned j only when j > i (a half list; the pair's force is applied to both),
// and for every ghost j (one-sided: the ghost's owner lists its own copy of the pair). Pairs of
// two prescribed-motion particles are never listed. The list stays valid while no two particles
// have moved by more than the skin relative to each other since it was built (the engine's check:
// engine/rebuild_check.hpp).
//
// Threads: binning is a counting sort with per-thread histograms, and the list is built in
// per-thread segments (static ranges of i) concatenated by a prefix sum. Both give exactly the
// order of the serial build, so the list is the same for every thread count.
//
// Half stencil: the grid starts at the owned particles' lower corner (whole cells added below it
// for ghosts) with the axes of grid_axes(owned extent, periodic) — the grid of spatial_order. When
// the owned particles are in that grid's cell order (the engine sorts them at every rebuild), every
// owned particle of an earlier cell has a smaller index and fails the half list's j > i: the scan
// then visits only the ghosts of the cells before i's (about half the candidates fewer), and the
// list is the very same, entry for entry, as with the full stencil.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "demix/core/particles.hpp"

namespace demix {

struct NeighborList {
  std::vector<std::uint32_t> first;  ///< entries of owned particle i: [first[i], first[i+1])
  std::vector<std::uint32_t> other;  ///< local index of the partner j
  std::size_t size() const { return other.size(); }
  /// Whether the last build used the half stencil (the owned particles were in cell order).
  bool half_stencil = false;
  /// Allows the half stencil (tests compare it with the full one).
  bool allow_half_stencil = true;

  /// Scratch arrays of the cell grid, kept so that rebuilds do not allocate in steady state.
  struct Scratch {
    std::vector<std::uint32_t> cell_of, cell_start, sorted, hist, block;
    std::vector<std::uint32_t> ghost_start;  ///< per cell: the first slot of a ghost (owned come first)
    /// Particle sorted[s] at slot s, for the scan: position and radius (negative: prescribed).
    std::vector<double> px, py, pz, pr;
    std::vector<std::vector<std::uint32_t>> segment;  ///< per-thread list segments
  } scratch;
};

/// Builds the list with a cell grid whose cell edge is at least 2 R_max + skin, on `threads`
/// OpenMP threads (the result does not depend on the thread count). `periodic` picks the grid's
/// axes as in spatial_order (pass the domain's, so that the half stencil applies after a sort).
void build_neighbor_list(const Particles& p, double skin, NeighborList& out, int threads = 1,
                         const std::array<bool, 3>& periodic = {true, true, true});

/// O(N²) reference: the same pairs, found by testing every pair. Used by tests.
void brute_force_neighbor_list(const Particles& p, double skin, NeighborList& out);

/// An order of the owned particles by the cell (edge `edge`) that holds them, so that particles
/// close in space are close in memory, with the axes of grid_axes(extent, periodic). Stable: equal
/// cells keep their order, and an already sorted system maps to the identity. Same result for
/// every thread count. `scratch` is a list's scratch (shared: the list build overwrites it).
///
/// Threads take contiguous ranges of this order, so the slowest axis decides where their ranges
/// meet, and each meeting plane costs cache lines that cross between cores every step: across a
/// wall-bounded axis two threads meet on one plane, across a periodic axis on two (one of them
/// through the periodic images).
void spatial_order(const Particles& p, double edge, std::vector<std::size_t>& order, NeighborList::Scratch& scratch,
                   const std::array<bool, 3>& periodic = {true, true, true}, int threads = 1);

/// Axes of a cell grid from fastest to slowest varying index for a box of these extents. The slowest
/// is an axis more than twice as long as each other one (a replicated box), else the longest axis
/// that is not periodic (z on a tie), else z; the other two follow in index order.
std::array<int, 3> grid_axes(const double extent[3], const std::array<bool, 3>& periodic);

/// Largest radius over owned and ghost particles.
double max_radius(const Particles& p);

}  // namespace demix
