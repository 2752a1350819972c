#include "demix/scenario/packing.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <vector>

#include "demix/core/error.hpp"
#include "demix/neighbor/verlet_list.hpp"

namespace demix {

RelaxResult relax_overlaps(Particles& p, const Domain& d, const Vec3& lo, const Vec3& hi, double tolerance,
                           int max_iterations) {
  const Confinement box = [&](Vec3& x, double radius) {
    for (int k = 0; k < 3; ++k) {
      if (d.periodic[k]) continue;
      x[k] = std::clamp(x[k], lo[k] + radius, hi[k] - radius);
    }
  };
  return relax_overlaps(p, d, box, tolerance, max_iterations);
}

RelaxResult relax_overlaps(Particles& p, const Domain& d, const Confinement& confine, double tolerance,
                           int max_iterations) {
  const std::size_t n = p.n_owned;
  const double cutoff = 2.0 * max_radius(p);
  std::vector<GhostLink> links;
  NeighborList list;
  std::vector<Vec3> shift(n);
  RelaxResult r;
  auto clamp_into_box = [&](std::size_t i) { confine(p.pos[i], p.radius[i]); };
  for (std::size_t i = 0; i < n; ++i) {
    if (p.is_free(i)) clamp_into_box(i);
  }
  // The list is kept while no particle has moved more than half the skin.
  const double skin = 0.2 * cutoff;
  std::vector<Vec3> x_built;
  bool stale = true;
  for (r.iterations = 0; r.iterations < max_iterations; ++r.iterations) {
    if (stale) {
      p.drop_ghosts();
      for (std::size_t i = 0; i < n; ++i) {
        const ImageTransform t = d.wrap(p.pos[i]);
        p.pos[i] = t.point(p.pos[i]);
      }
      make_ghosts(p, d, cutoff + skin, links);
      build_neighbor_list(p, skin, list);
      x_built.assign(p.pos.begin(), p.pos.begin() + static_cast<long>(n));
      stale = false;
    } else {
      refresh_ghosts(p, links);
    }
    std::fill(shift.begin(), shift.end(), Vec3{});
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k) {
        const std::size_t j = list.other[k];
        const Vec3 dx = p.pos[j] - p.pos[i];
        const double dist = norm(dx);
        const double overlap = p.radius[i] + p.radius[j] - dist;
        if (overlap <= 0.0) continue;
        worst = std::max(worst, overlap / (2.0 * std::min(p.radius[i], p.radius[j])));
        const Vec3 nrm = dist > 0.0 ? dx / dist : Vec3{1, 0, 0};
        const bool fi = p.is_free(i), fj = p.is_free(j);
        // Slight over-push (1.01) so that pairs do not creep towards contact forever.
        const double share_i = fi ? (fj ? 0.505 : 1.01) : 0.0;
        const double share_j = fj ? (fi ? 0.505 : 1.01) : 0.0;
        shift[i] -= (share_i * overlap) * nrm;
        if (j < n) shift[j] += (share_j * overlap) * nrm;
        // A pair with a ghost is listed by both owners, so each moves its own particle only.
      }
    }
    r.max_relative_overlap = worst;
    if (worst <= tolerance) break;
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.is_free(i)) continue;
      p.pos[i] += shift[i];
      clamp_into_box(i);
      stale = stale || norm2(p.pos[i] - x_built[i]) > 0.25 * skin * skin;
    }
  }
  p.drop_ghosts();
  for (std::size_t i = 0; i < n; ++i) p.pos[i] = d.wrap(p.pos[i]).point(p.pos[i]);
  if (r.max_relative_overlap > tolerance) {
    throw InputError(
        fmt::format("could not place the particles without overlap: after {} relaxation sweeps the largest "
                    "overlap is still {:.3g} of a diameter (tolerance {:.3g}); the solids fraction is too high "
                    "for random placement (allowed: below about 0.62 for these mixtures)",
                    r.iterations, r.max_relative_overlap, tolerance));
  }
  return r;
}

}  // namespace demix
