// Velocity Verlet [3.3], the engine's default integrator, in two parallel regions per step:
//   1. drift: half kick v += (dt/2) F/m, ω += (dt/2) M/J and drift x += dt v of the free particles,
//      the prescribed motion of the others, and the bounds of the displacements since the list
//      build (rebuild check), in one pass over each thread's range;
//   2. the force region (force_region.cpp): ghost refresh (unless the lists were rebuilt), forces
//      at the new positions, and the second half kick, each particle as soon as its force is
//      complete.
// The springs are advanced inside the pair loop (VerletSprings, spring_policy.hpp).
#include <omp.h>
#include <cmath>

#include "demix/engine/simulation.hpp"
#include "demix/engine/spring_policy.hpp"

namespace demix {

template <bool kProfile>
DisplacementBounds Simulation::verlet_drift(double& probe) {
  Particles& P = particles_;
  const double half = 0.5 * opt_.dt;
  const double t0 = time_;
  DisplacementBounds moved;  // since the build (rebuild_check.hpp)
  const Vec3* x0 = x_at_build_.data();
  const double fork = PhaseTimer<kProfile>::fork_time();
  double sum = 0.0;  // finite if and only if every new position and spin is
#pragma omp parallel num_threads(threads_) reduction(merge_bounds : moved) reduction(+ : sum)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    if (t == 0) ranges_.observe_team(static_cast<int>(team));
    PhaseTimer<kProfile> timer(prof_, t, fork, StepProfile::drift);
    // The pair loop's ranges: each thread updates the particles whose forces it computed (a short
    // team: range r on thread r mod team, as in the force region).
    for (std::size_t r = t; r < static_cast<std::size_t>(threads_); r += team) {
      const std::size_t e = ranges_.end(r);
      const std::size_t shared_end = ranges_.spill_end(r);  // lower ranges read [begin(r), shared_end)
      for (std::size_t i = ranges_.begin(r); i < e; ++i) {
        if (i + kWriteAhead < shared_end) {
          __builtin_prefetch(&P.pos[i + kWriteAhead], 1);
          __builtin_prefetch(&P.vel[i + kWriteAhead], 1);
          __builtin_prefetch(&P.omega[i + kWriteAhead], 1);
        }
        if (P.is_free(i)) {
          P.vel[i] += (half * P.inv_mass[i]) * P.force[i];
          P.omega[i] += (half * P.inv_inertia[i]) * P.torque[i];
          P.pos[i] += opt_.dt * P.vel[i];
        } else {
          move_one(i, t0, opt_.dt, P.pos[i]);
        }
        const Vec3 d = P.pos[i] - x0[i];
        moved.add(d);
        sum += (d.x + d.y + d.z) + (P.omega[i].x + P.omega[i].y + P.omega[i].z);
      }
    }  // ranges of this thread
    timer.close(StepProfile::drift);
    phase_end_[t] = timer.last_mark();
  }
  if constexpr (kProfile) {
    const double join = omp_get_wtime();
    for (int t = 0; t < ranges_.team_seen(); ++t) {
      prof_.wait[static_cast<std::size_t>(t)][StepProfile::drift] += join - phase_end_[static_cast<std::size_t>(t)];
    }
    ++prof_.steps;
  }
  probe = sum;
  return moved;
}

void Simulation::step_velocity_verlet() {
  double probe = 0.0;
  const DisplacementBounds moved = opt_.profile ? verlet_drift<true>(probe) : verlet_drift<false>(probe);
  note_team();
  move_walls(time_, opt_.dt);
  time_ += opt_.dt;
  ++step_;
  // Before the rebuild: a non-finite position must not reach the cell grid's integer casts.
  if (!std::isfinite(probe)) stop_non_finite("position or angular velocity");
  const bool expired = lists_expired(moved);
  if (expired) rebuild();
  force_time_ = time_;
  // Ghost refresh (unless rebuilt), forces and the second half kick, in one parallel region.
  compute_forces(detail::VerletSprings{history_.springs(), history_.touched(), opt_.dt},
                 detail::VerletSprings{wall_list_.springs(), nullptr, opt_.dt}, !expired, 0.5 * opt_.dt);
}

}  // namespace demix
