#include "demix/neighbor/verlet_list.hpp"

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

void build_neighbor_list(const Particles& p, double skin, NeighborList& out) {
  const std::size_t n = p.size();
  out.first.assign(p.n_owned + 1, 0);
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

  for (std::size_t i = 0; i < p.n_owned; ++i) {
    out.first[i] = static_cast<std::uint32_t>(out.other.size());
    const Vec3& x = p.pos[i];
    const int cx = coord(x, 0), cy = coord(x, 1), cz = coord(x, 2);
    for (int z = std::max(0, cz - 1); z <= std::min(dim[2] - 1, cz + 1); ++z) {
      for (int y = std::max(0, cy - 1); y <= std::min(dim[1] - 1, cy + 1); ++y) {
        for (int xx = std::max(0, cx - 1); xx <= std::min(dim[0] - 1, cx + 1); ++xx) {
          const std::size_t c = (static_cast<std::size_t>(z) * dim[1] + y) * dim[0] + xx;
          for (std::uint32_t s = cell_start[c]; s < cell_start[c + 1]; ++s) {
            const std::size_t j = sorted[s];
            if (listed(p, i, j, skin)) out.other.push_back(static_cast<std::uint32_t>(j));
          }
        }
      }
    }
    // Ascending partner order makes the list independent of the cell layout.
    std::sort(out.other.begin() + out.first[i], out.other.end());
  }
  out.first[p.n_owned] = static_cast<std::uint32_t>(out.other.size());
}

}  // namespace demix
