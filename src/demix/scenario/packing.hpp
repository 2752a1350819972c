#pragma once
// Random non-overlapping placement of spheres by overlap relaxation: centres are drawn uniformly
// in a box and then pushed apart pair by pair (each overlap removed half by each free partner, or
// wholly by the free one against a fixed obstacle) until the largest overlap is below a tolerance.
// This is steepest descent on the harmonic overlap energy; it converges for any solids fraction
// below jamming (≈ 0.64 for the dissertation's mixtures).
#include <cstdint>
#include <functional>

#include "demix/boundary/periodic.hpp"
#include "demix/core/particles.hpp"

namespace demix {

struct RelaxResult {
  double max_relative_overlap = 0.0;  ///< largest overlap / smaller diameter of the pair
  int iterations = 0;
};

/// Relaxes the free owned particles of `p`; prescribed ones are fixed obstacles. Centres stay in
/// [lo + r, hi − r] along the non-periodic axes of `d`. Ghosts must not exist.
/// Throws InputError when the tolerance is not reached within max_iterations (too dense).
RelaxResult relax_overlaps(Particles& p, const Domain& d, const Vec3& lo, const Vec3& hi, double tolerance,
                           int max_iterations);

/// Moves a free particle's centre (of radius r) back into its allowed region, in place.
using Confinement = std::function<void(Vec3& x, double r)>;

/// The same with any confinement (e.g. an annulus), applied after every sweep instead of the box.
RelaxResult relax_overlaps(Particles& p, const Domain& d, const Confinement& confine, double tolerance,
                           int max_iterations);

}  // namespace demix
