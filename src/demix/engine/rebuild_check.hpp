#pragma once
// When the Verlet lists expire: bounds of the particles' displacements since the last build.
//
// A pair (i, j) is listed when its gap is below the skin s at the build, |x_j − x_i| < R_i + R_j + s.
// An unlisted pair can therefore touch only after its relative displacement exceeds the skin,
// |Δx_j − Δx_i| > s. The common criterion bounds that by 2 max_k |Δx_k| and rebuilds at
// max |Δx| > s / 2. But only relative motion matters: for any vector W,
//   |Δx_j − Δx_i| ≤ |Δx_j − W| + |Δx_i − W| ≤ 2 max_k |Δx_k − W|,
// so the pair list also holds while 2 max_k |Δx_k − W| ≤ s. With W the centre of the axis-aligned
// box [lo, hi] that holds every Δx_k this bound is never worse than the box's diagonal, and it
// discounts what all particles share: the mean flow past the fixed spheres of rough walls (which
// sit at Δx = 0, one corner of the box), or a drift of the whole packing.
//
// Static walls are listed within R + s of the particle at the build: a particle may move by s
// before it can reach an unlisted wall, so the wall list holds while max |Δx| ≤ s. (Moving walls
// are always listed.)
//
// Both bounds need the images of a particle to move like the particle: true for periodic
// translations, not for a rotational sector, whose image moves by the rotated displacement; there
// only the common criterion applies (|R Δx| = |Δx|).
//
// The reductions are minima and maxima, exact in any order, and the verdict depends on the
// positions and those of the build only (not on earlier steps): it is the same for every thread
// count and after a restart.
#include <algorithm>
#include <limits>

#include "demix/core/vec3.hpp"

namespace demix {

struct DisplacementBounds {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};
  double max2 = 0.0;  ///< largest |Δx|²

  void add(const Vec3& d) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], d[k]);
      hi[k] = std::max(hi[k], d[k]);
    }
    max2 = std::max(max2, norm2(d));
  }
  void merge(const DisplacementBounds& o) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], o.lo[k]);
      hi[k] = std::max(hi[k], o.hi[k]);
    }
    max2 = std::max(max2, o.max2);
  }

  Vec3 centre() const { return 0.5 * (lo + hi); }
};

/// Whether the lists built with skin s may miss a contact now, from the displacements' bounds b
/// and, only where those do not decide, far2() = max_k |Δx_k − b.centre()|² (a second pass over
/// the particles). translated_images: every periodic image is a translation (no sector).
template <class Far2>
bool lists_expired(const DisplacementBounds& b, double skin, bool translated_images, Far2&& far2) {
  if (!(b.hi.x >= b.lo.x)) return false;  // no particle
  const double s2 = skin * skin;
  if (b.max2 > s2) return true;          // a wall may be in reach
  if (4.0 * b.max2 <= s2) return false;  // 2 max |Δx| ≤ s
  if (!translated_images) return true;
  if (norm2(b.hi - b.lo) <= s2) return false;  // the box's diagonal bounds 2 max |Δx − W| from above
  return 4.0 * far2() > s2;
}

// OpenMP reduction of the bounds over threads: reduction(merge_bounds : b).
#pragma omp declare reduction(merge_bounds:DisplacementBounds \
                              : omp_out.merge(omp_in)) initializer(omp_priv = DisplacementBounds{})

}  // namespace demix
