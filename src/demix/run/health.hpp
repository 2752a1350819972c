#pragma once
// What the runner measures at each thermo row, and the health checks that stop a run that has
// gone physically wrong (non-finite state, runaway overlaps, particles far outside the cell)
// with a message naming the particle, the time and the likely cause.
#include <cstddef>

#include "demix/engine/simulation.hpp"

namespace demix {

struct Thermo {
  double kinetic, rotational;  ///< J, of the flowing particles
  Vec3 mean_velocity;          ///< mass-weighted, of the flowing particles, m/s
  std::size_t contacts;
  double max_overlap, max_overlap_rel;  ///< m, and over the smaller radius of the pair
};

Thermo measure(const Simulation& sim);

/// Throws SimulationError for a non-finite position or velocity, an overlap above
/// `max_fraction` of a radius, or a particle far outside the cell: beyond half a box length past
/// a non-periodic face, or, in a periodic sector about z, at r above 1.5 times the cell's outer
/// radius (the largest |x| or |y| of the box).
void check_health(const Simulation& sim, const Thermo& th, double max_fraction);

}  // namespace demix
