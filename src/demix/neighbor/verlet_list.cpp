#include "demix/neighbor/verlet_list.hpp"

#include "demix/core/buffers.hpp"
#include "demix/neighbor/candidate_scan.hpp"

#include <omp.h>
#include <algorithm>
#include <cmath>
#include <limits>

namespace demix {

double max_radius(const Particles& p) {
  double r = 0.0;
  for (double ri : p.radius) r = std::max(r, ri);
  return r;
}

std::array<int, 3> grid_axes(const double extent[3], const std::array<bool, 3>& periodic) {
  auto with_last = [](int k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    return std::array<int, 3>{std::min(a, b), std::max(a, b), k};
  };
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    if (extent[k] > 2.0 * extent[a] && extent[k] > 2.0 * extent[b]) return with_last(k);
  }
  int slowest = 2;
  for (int k = 1; k >= 0; --k) {
    if (!periodic[static_cast<std::size_t>(k)] &&
        (periodic[static_cast<std::size_t>(slowest)] || extent[k] > extent[slowest]))
      slowest = k;
  }
  return with_last(slowest);
}

namespace {

/// Whether (i, j) belongs to the list: i owned, j a later owned particle or any ghost; not two
/// prescribed particles; gap below the skin.
inline bool listed(const Particles& p, std::size_t i, std::size_t j, double skin) {
  if (j < p.n_owned && j <= i) return false;
  if (!p.is_free(i) && !p.is_free(j)) return false;
  const Vec3 d = p.pos[j] - p.pos[i];
  const double reach = p.radius[i] + p.radius[j] + skin;
  return norm2(d) < reach * reach;
}

/// First index of thread t's static range of [0, n) over T threads.
inline std::size_t chunk(std::size_t n, int t, int T) {
  return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(T);
}

/// Stable counting sort of the indices [0, n) by key[i] < n_keys: start[c] (n_keys + 1 entries) is
/// the first slot of key c, out[slot] the index. With T > 1 threads each thread counts its static
/// range into its own histogram; slots are handed out cell by cell, thread by thread, which is
/// exactly the serial order.
/// The histograms are reserved once for the grid's bound of `max_keys` cells per thread, so that
/// the grid's changes from rebuild to rebuild never allocate.
template <class Idx, class Out>
void counting_sort(const Idx* key, std::size_t n, std::size_t n_keys, std::size_t max_keys, Idx* start, Out* out,
                   std::vector<Idx>& hist, std::vector<Idx>& block, int T) {
  const std::size_t slots = static_cast<std::size_t>(std::max(1, T)) * n_keys;
  reserve_with_headroom(hist, static_cast<std::size_t>(std::max(1, T)) * std::max(n_keys, max_keys));
  if (T <= 1) {
    std::fill(start, start + n_keys + 1, Idx{0});
    for (std::size_t i = 0; i < n; ++i) ++start[key[i] + 1];
    for (std::size_t c = 0; c < n_keys; ++c) start[c + 1] += start[c];
    hist.assign(start, start + n_keys);
    for (std::size_t i = 0; i < n; ++i) out[hist[key[i]]++] = static_cast<Out>(i);
    return;
  }
  hist.resize(slots);
  reserve_with_headroom(block, static_cast<std::size_t>(T) + 1);
  block.resize(static_cast<std::size_t>(T) + 1);
#pragma omp parallel num_threads(T)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::size_t b = chunk(n, t, nt), e = chunk(n, t + 1, nt);
    Idx* h = hist.data() + static_cast<std::size_t>(t) * n_keys;
    std::fill(h, h + n_keys, Idx{0});
    for (std::size_t i = b; i < e; ++i) ++h[key[i]];
#pragma omp barrier
    const std::size_t cb = chunk(n_keys, t, nt), ce = chunk(n_keys, t + 1, nt);
    Idx sum = 0;
    for (std::size_t c = cb; c < ce; ++c) {
      for (int u = 0; u < nt; ++u) sum += hist[static_cast<std::size_t>(u) * n_keys + c];
    }
    block[static_cast<std::size_t>(t) + 1] = sum;
#pragma omp barrier
#pragma omp single
    {
      block[0] = 0;
      for (int u = 1; u <= nt; ++u) block[static_cast<std::size_t>(u)] += block[static_cast<std::size_t>(u) - 1];
    }
    Idx run = block[static_cast<std::size_t>(t)];
    for (std::size_t c = cb; c < ce; ++c) {
      start[c] = run;
      for (int u = 0; u < nt; ++u) {
        Idx& slot = hist[static_cast<std::size_t>(u) * n_keys + c];
        const Idx count = slot;
        slot = run;
        run += count;
      }
    }
    if (t == nt - 1) start[n_keys] = run;
#pragma omp barrier
    for (std::size_t i = b; i < e; ++i) out[h[key[i]]++] = static_cast<Out>(i);
  }
}

/// Bounding box of positions [0, n), reduced over T threads (min/max: exact in any order).
void bounds(const Vec3* x, std::size_t n, int T, Vec3& lo, Vec3& hi) {
  double lx = std::numeric_limits<double>::max(), ly = lx, lz = lx;
  double hx = -lx, hy = -lx, hz = -lx;
#pragma omp parallel for num_threads(T) schedule(static) reduction(min : lx, ly, lz) reduction(max : hx, hy, hz)
  for (std::size_t i = 0; i < n; ++i) {
    lx = std::min(lx, x[i].x);
    ly = std::min(ly, x[i].y);
    lz = std::min(lz, x[i].z);
    hx = std::max(hx, x[i].x);
    hy = std::max(hy, x[i].y);
    hz = std::max(hz, x[i].z);
  }
  lo = {lx, ly, lz};
  hi = {hx, hy, hz};
}

}  // namespace

void brute_force_neighbor_list(const Particles& p, double skin, NeighborList& out) {
  out.first.assign(p.n_owned + 1, 0);
  out.other.clear();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    out.first[i] = static_cast<std::uint32_t>(out.other.size());
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (listed(p, i, j, skin)) out.other.push_back(static_cast<std::uint32_t>(j));
    }
  }
  out.first[p.n_owned] = static_cast<std::uint32_t>(out.other.size());
}

void spatial_order(const Particles& p, double edge, std::vector<std::size_t>& order, NeighborList::Scratch& s,
                   const std::array<bool, 3>& periodic, int threads) {
  const int T = std::max(1, threads);
  const std::size_t n = p.n_owned;
  order.resize(n);
  if (n == 0) return;
  Vec3 lo, hi;
  bounds(p.pos.data(), n, T, lo, hi);
  std::size_t dim[3];
  for (int k = 0; k < 3; ++k) dim[k] = static_cast<std::size_t>((hi[k] - lo[k]) / edge) + 1;
  while (dim[0] * dim[1] * dim[2] > 4 * n + 64) {  // a stray particle must not blow up the grid
    edge *= 1.25;
    for (int k = 0; k < 3; ++k) dim[k] = static_cast<std::size_t>((hi[k] - lo[k]) / edge) + 1;
  }
  const double extent[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  const std::array<int, 3> a = grid_axes(extent, periodic);
  const std::size_t n_cells = dim[0] * dim[1] * dim[2];
  reserve_with_headroom(s.cell_of, n);
  reserve_with_headroom(s.cell_start, 4 * n + 65);
  s.cell_of.resize(n);
  s.cell_start.resize(n_cells + 1);
  std::uint32_t* cell = s.cell_of.data();
  const Vec3* x = p.pos.data();
#pragma omp parallel for num_threads(T) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t c[3];
    for (int k = 0; k < 3; ++k) c[k] = std::min(dim[k] - 1, static_cast<std::size_t>((x[i][k] - lo[k]) / edge));
    cell[i] = static_cast<std::uint32_t>((c[a[2]] * dim[a[1]] + c[a[1]]) * dim[a[0]] + c[a[0]]);
  }
  counting_sort(cell, n, n_cells, 4 * n + 65, s.cell_start.data(), order.data(), s.hist, s.block, T);
}

void build_neighbor_list(const Particles& p, double skin, NeighborList& out, int threads,
                         const std::array<bool, 3>& periodic) {
  const int T = std::max(1, threads);
  const std::size_t n = p.size();
  const std::size_t n_owned = p.n_owned;
  reserve_with_headroom(out.first, n_owned + 1);
  out.first.assign(n_owned + 1, 0);
  if (n == 0) {
    out.other.clear();
    return;
  }

  // The grid starts at the owned particles' lower corner `lo` (spatial_order's), with `shift`
  // whole cells added below it for the ghosts.
  Vec3 lo, hi, all_lo, all_hi;
  const std::size_t n_grid = n_owned > 0 ? n_owned : n;
  bounds(p.pos.data(), n_grid, T, lo, hi);
  all_lo = lo, all_hi = hi;
  if (n > n_grid) {
    Vec3 glo, ghi;
    bounds(p.pos.data() + n_grid, n - n_grid, T, glo, ghi);
    for (int k = 0; k < 3; ++k) all_lo[k] = std::min(all_lo[k], glo[k]), all_hi[k] = std::max(all_hi[k], ghi[k]);
  }
  double edge = 2.0 * max_radius(p) + skin;
  int dim[3], shift[3];
  // Keep the grid at most a few cells per particle, even if one particle strayed far away.
  auto cells_for = [&](double e) {
    double c = 1.0;
    for (int k = 0; k < 3; ++k) {
      shift[k] = static_cast<int>(std::ceil((lo[k] - all_lo[k]) / e));
      dim[k] = shift[k] + static_cast<int>(std::floor((all_hi[k] - lo[k]) / e)) + 1;
      c *= dim[k];
    }
    return c;
  };
  while (cells_for(edge) > 4.0 * static_cast<double>(n) + 64.0) edge *= 1.25;
  const std::size_t n_cells = static_cast<std::size_t>(dim[0]) * dim[1] * dim[2];
  const double extent[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  const std::array<int, 3> ax = grid_axes(extent, periodic);  // ax[0]: along the contiguous rows
  const int a0 = ax[0], a1 = ax[1], a2 = ax[2];

  // Counting sort of particles into cells.
  auto& cell_of = out.scratch.cell_of;
  auto& cell_start = out.scratch.cell_start;
  auto& sorted = out.scratch.sorted;
  reserve_with_headroom(cell_of, n);
  reserve_with_headroom(sorted, n);
  // The grid never has more than 4 n + 64 cells (see above): reserve that once.
  reserve_with_headroom(cell_start, 4 * n + 65);
  cell_of.resize(n);
  sorted.resize(n);
  cell_start.resize(n_cells + 1);
  const Vec3* pos = p.pos.data();
  const double* rad = p.radius.data();
  const int* mot = p.motion.data();
  // For an owned particle exactly spatial_order's cell coordinate (same lo, edge and expression),
  // plus the shift.
  auto coord = [&](const Vec3& x, int k) {
    return std::clamp(shift[k] + static_cast<int>(std::floor((x[k] - lo[k]) / edge)), 0, dim[k] - 1);
  };
  std::uint32_t* cell = cell_of.data();
#pragma omp parallel for num_threads(T) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = pos[i];
    const std::size_t c = (static_cast<std::size_t>(coord(x, a2)) * dim[a1] + coord(x, a1)) * dim[a0] + coord(x, a0);
    cell[i] = static_cast<std::uint32_t>(c);
  }
  counting_sort(cell, n, n_cells, 4 * n + 65, cell_start.data(), sorted.data(), out.scratch.hist, out.scratch.block, T);
  const std::uint32_t* start = cell_start.data();
  const std::uint32_t* srt = sorted.data();
  // Half stencil if the owned particles are in cell order; then, per cell, where its ghosts start
  // (the counting sort is stable: a cell's owned particles come first).
  int in_order = 1;
  if (out.allow_half_stencil) {
#pragma omp parallel for num_threads(T) schedule(static) reduction(min : in_order)
    for (std::size_t i = 1; i < n_owned; ++i) in_order = std::min(in_order, cell[i] >= cell[i - 1] ? 1 : 0);
  }
  const bool half = out.allow_half_stencil && in_order == 1;
  out.half_stencil = half;
  auto& ghost_start = out.scratch.ghost_start;
  if (half) {
    reserve_with_headroom(ghost_start, 4 * n + 65);
    ghost_start.resize(n_cells);
    std::uint32_t* gs = ghost_start.data();
#pragma omp parallel for num_threads(T) schedule(static)
    for (std::size_t c = 0; c < n_cells; ++c) {
      std::uint32_t s = start[c];
      while (s < start[c + 1] && srt[s] < n_owned) ++s;
      gs[c] = s;
    }
  }
  const std::uint32_t* gs = ghost_start.data();
  // Positions and radii in cell order: the scan below reads them contiguously.
  auto& S = out.scratch;
  for (std::vector<double>* v : {&S.px, &S.py, &S.pz, &S.pr}) {
    reserve_with_headroom(*v, n);
    v->resize(n);
  }
  double *px = S.px.data(), *py = S.py.data(), *pz = S.pz.data(), *pr = S.pr.data();
#pragma omp parallel for num_threads(T) schedule(static)
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t j = srt[s];
    px[s] = pos[j].x, py[s] = pos[j].y, pz[s] = pos[j].z;
    pr[s] = mot[j] == kFreeParticle ? rad[j] : -rad[j];
  }
  const detail::CandidateRows rows{px, py, pz, pr, srt};

  // For each owned particle, scan the 3 × 3 rows of cells around it; along the fastest axis the
  // three cells of a row are contiguous in `sorted`, so each row is one range, tested by
  // keep_candidates (candidate_scan.hpp). With the half stencil, rows before i's and the cell
  // before i's hold owned particles j < i only: just their ghosts are tested, and the kept entries
  // are the same in the same order. `seg` only grows, `used` is its filled part.
  auto scan = [&](std::size_t i, std::vector<std::uint32_t>& seg, std::size_t used) {
    const Vec3 x = pos[i];
    const detail::ScanParticle self{x, rad[i] + skin, static_cast<std::uint32_t>(i),
                                    static_cast<std::uint32_t>(n_owned), mot[i] == kFreeParticle};
    auto keep = [&](std::uint32_t s_begin, std::uint32_t s_end) {
      if (s_end <= s_begin) return;
      if (used + (s_end - s_begin) > seg.size())
        seg.resize(std::max(seg.size() + seg.size() / 4, used + (s_end - s_begin) + 1024));
      used = detail::keep_candidates<detail::kSimdCandidates>(rows, s_begin, s_end, self, seg.data(), used);
    };
    const int c0 = coord(x, a0), c1 = coord(x, a1), c2 = coord(x, a2);
    const int x0 = std::max(0, c0 - 1), x1 = std::min(dim[a0] - 1, c0 + 1);
    for (int u = std::max(0, c2 - 1); u <= std::min(dim[a2] - 1, c2 + 1); ++u) {
      for (int v = std::max(0, c1 - 1); v <= std::min(dim[a1] - 1, c1 + 1); ++v) {
        const std::size_t row = (static_cast<std::size_t>(u) * dim[a1] + v) * dim[a0];
        if (half && (u < c2 || (u == c2 && v < c1))) {
          for (int w = x0; w <= x1; ++w) keep(gs[row + w], start[row + w + 1]);
        } else if (half && u == c2 && v == c1) {
          if (x0 < c0) keep(gs[row + x0], start[row + x0 + 1]);
          keep(start[row + c0], start[row + x1 + 1]);
        } else {
          keep(start[row + x0], start[row + x1 + 1]);
        }
      }
    }
    return used;
  };

  // Per-thread segments over static ranges of i, concatenated in thread order (one thread scans
  // straight into the list: no second buffer as large as the list).
  std::uint32_t* first = out.first.data();
  if (T == 1) {
    std::size_t used = 0;
    for (std::size_t i = 0; i < n_owned; ++i) {
      first[i] = static_cast<std::uint32_t>(used);
      used = scan(i, out.other, used);
    }
    out.other.resize(used);
    first[n_owned] = static_cast<std::uint32_t>(used);
    return;
  }
  auto& segment = out.scratch.segment;
  if (segment.size() < static_cast<std::size_t>(T)) segment.resize(static_cast<std::size_t>(T));
  auto& block = out.scratch.block;
  reserve_with_headroom(block, static_cast<std::size_t>(T) + 1);
  block.resize(static_cast<std::size_t>(T) + 1);
#pragma omp parallel num_threads(T)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::size_t b = chunk(n_owned, t, nt), e = chunk(n_owned, t + 1, nt);
    std::vector<std::uint32_t>& seg = segment[static_cast<std::size_t>(t)];
    std::size_t used = 0;
    for (std::size_t i = b; i < e; ++i) {
      first[i] = static_cast<std::uint32_t>(used);
      used = scan(i, seg, used);
    }
    block[static_cast<std::size_t>(t) + 1] = static_cast<std::uint32_t>(used);
#pragma omp barrier
#pragma omp single
    {
      block[0] = 0;
      for (int u = 1; u <= nt; ++u) block[static_cast<std::size_t>(u)] += block[static_cast<std::size_t>(u) - 1];
      reserve_with_headroom(out.other, block[static_cast<std::size_t>(nt)]);
      out.other.resize(block[static_cast<std::size_t>(nt)]);
      first[n_owned] = block[static_cast<std::size_t>(nt)];
    }
    const std::uint32_t off = block[static_cast<std::size_t>(t)];
    for (std::size_t i = b; i < e; ++i) first[i] += off;
    std::copy(seg.begin(), seg.begin() + static_cast<std::ptrdiff_t>(used), out.other.begin() + off);
  }
}

}  // namespace demix
