#include "demix/neighbor/verlet_list.hpp"

#include "demix/core/buffers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace demix {

double max_radius(const Particles& p) {
  double r = 0.0;
  for (double ri : p.radius) r = std::max(r, ri);
  return r;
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

void spatial_order(const Particles& p, double edge, std::vector<std::size_t>& order,
                   std::vector<std::size_t>& cell, std::vector<std::size_t>& start) {
  const std::size_t n = p.n_owned;
  order.resize(n);
  if (n == 0) return;
  Vec3 lo = p.pos[0], hi = p.pos[0];
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p.pos[i][k]);
      hi[k] = std::max(hi[k], p.pos[i][k]);
    }
  }
  std::size_t dim[3];
  for (int k = 0; k < 3; ++k) dim[k] = static_cast<std::size_t>((hi[k] - lo[k]) / edge) + 1;
  while (dim[0] * dim[1] * dim[2] > 4 * n + 64) {  // a stray particle must not blow up the grid
    edge *= 1.25;
    for (int k = 0; k < 3; ++k) dim[k] = static_cast<std::size_t>((hi[k] - lo[k]) / edge) + 1;
  }
  reserve_with_headroom(cell, n);
  reserve_with_headroom(start, 4 * n + 65);
  cell.resize(n);
  start.assign(dim[0] * dim[1] * dim[2] + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t c[3];
    for (int k = 0; k < 3; ++k) c[k] = std::min(dim[k] - 1, static_cast<std::size_t>((p.pos[i][k] - lo[k]) / edge));
    cell[i] = (c[2] * dim[1] + c[1]) * dim[0] + c[0];
    ++start[cell[i] + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  for (std::size_t i = 0; i < n; ++i) order[start[cell[i]]++] = i;  // counting sort: stable
}

void build_neighbor_list(const Particles& p, double skin, NeighborList& out) {
  const std::size_t n = p.size();
  reserve_with_headroom(out.first, p.n_owned + 1);
  out.first.assign(p.n_owned + 1, 0);
  reserve_with_headroom(out.other, out.other.size());
  out.other.clear();
  if (n == 0) return;

  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  for (const Vec3& x : p.pos) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], x[k]);
      hi[k] = std::max(hi[k], x[k]);
    }
  }
  double edge = 2.0 * max_radius(p) + skin;
  // Keep the grid at most a few cells per particle, even if one particle strayed far away.
  auto cells_for = [&](double e) {
    double c = 1.0;
    for (int k = 0; k < 3; ++k) c *= std::floor((hi[k] - lo[k]) / e) + 1.0;
    return c;
  };
  while (cells_for(edge) > 4.0 * static_cast<double>(n) + 64.0) edge *= 1.25;
  int dim[3];
  for (int k = 0; k < 3; ++k) dim[k] = static_cast<int>(std::floor((hi[k] - lo[k]) / edge)) + 1;
  const std::size_t n_cells = static_cast<std::size_t>(dim[0]) * dim[1] * dim[2];

  // Counting sort of particles into cells.
  auto& cell_of = out.scratch.cell_of;
  auto& cell_start = out.scratch.cell_start;
  auto& sorted = out.scratch.sorted;
  auto& fill = out.scratch.fill;
  reserve_with_headroom(cell_of, n);
  reserve_with_headroom(sorted, n);
  // The grid never has more than 4 n + 64 cells (see above): reserve that once.
  reserve_with_headroom(cell_start, 4 * n + 65);
  reserve_with_headroom(fill, 4 * n + 65);
  cell_of.resize(n);
  sorted.resize(n);
  cell_start.assign(n_cells + 1, 0);
  auto coord = [&](const Vec3& x, int k) {
    return std::min(dim[k] - 1, static_cast<int>((x[k] - lo[k]) / edge));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.pos[i];
    const std::size_t c = (static_cast<std::size_t>(coord(x, 2)) * dim[1] + coord(x, 1)) * dim[0] +
                          coord(x, 0);
    cell_of[i] = static_cast<std::uint32_t>(c);
    ++cell_start[c + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) cell_start[c + 1] += cell_start[c];
  fill.assign(cell_start.begin(), cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);

  // For each owned particle, scan the 3 × 3 rows of cells around it; along x the three cells of
  // a row are contiguous in `sorted`, so each row is one range.
  const std::size_t n_owned = p.n_owned;
  for (std::size_t i = 0; i < n_owned; ++i) {
    out.first[i] = static_cast<std::uint32_t>(out.other.size());
    const Vec3 x = p.pos[i];
    const double ri = p.radius[i] + skin;
    const bool free_i = p.is_free(i);
    const int cx = coord(x, 0), cy = coord(x, 1), cz = coord(x, 2);
    const int x0 = std::max(0, cx - 1), x1 = std::min(dim[0] - 1, cx + 1);
    for (int z = std::max(0, cz - 1); z <= std::min(dim[2] - 1, cz + 1); ++z) {
      for (int y = std::max(0, cy - 1); y <= std::min(dim[1] - 1, cy + 1); ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * dim[1] + y) * dim[0];
        const std::uint32_t s_end = cell_start[row + x1 + 1];
        for (std::uint32_t s = cell_start[row + x0]; s < s_end; ++s) {
          const std::uint32_t j = sorted[s];
          if (j < n_owned && j <= i) continue;  // owned pairs once (half list)
          if (!free_i && !p.is_free(j)) continue;
          const Vec3 d = p.pos[j] - x;
          const double reach = ri + p.radius[j];
          if (norm2(d) < reach * reach) out.other.push_back(j);
        }
      }
    }
  }
  out.first[p.n_owned] = static_cast<std::uint32_t>(out.other.size());
}

}  // namespace demix
