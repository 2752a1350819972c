// Classical fourth-order Runge–Kutta on (x, v, ω, δ_t), the dissertation's scheme [§3.1]. The
// tangential springs are part of the state: their rate is v_t, and the first stage applies the
// Coulomb reset and the reset on separation to the step's starting springs (StageSprings,
// spring_policy.hpp). A stage whose positions leave the neighbour lists' validity starts the step
// again from its saved start, with lists built there.
#include <fmt/format.h>
#include <cmath>

#include "demix/core/buffers.hpp"
#include "demix/core/error.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/engine/spring_policy.hpp"

namespace demix {

std::size_t Simulation::Rk4Work::memory_bytes() const {
  std::size_t b = held(x0) + held(v0) + held(w0) + held(sum_x) + held(sum_v) + held(sum_w);
  for (const StageArrays* s : {&pairs, &walls}) b += held(s->slope) + held(s->rate) + held(s->sum);
  return b;
}

void Simulation::step_rk4() {
  if (rk4_attempt()) return;
  // A stage's positions left the lists' validity: the lists were rebuilt at the step's start.
  if (!rk4_attempt()) {
    throw SimulationError(fmt::format(
        "RK4 step {} (t = {:.9g} s): particles move by more than half the skin ({:g} m) within one step, so "
        "the neighbour lists cannot cover its stages; use a smaller dt or a larger skin",
        step_ + 1, time_, skin_));
  }
}

void Simulation::restore_step_start() {
  Particles& P = particles_;
  std::copy(rk4_.x0.begin(), rk4_.x0.end(), P.pos.begin());
  std::copy(rk4_.v0.begin(), rk4_.v0.end(), P.vel.begin());
  std::copy(rk4_.w0.begin(), rk4_.w0.end(), P.omega.begin());
  std::copy(rk4_.spring0.begin(), rk4_.spring0.end(), history_.spring_vector().begin());
  std::copy(rk4_.wall_spring0.begin(), rk4_.wall_spring0.end(), wall_list_.spring_vector().begin());
  set_pose(walls_, wall_start_);
}

bool Simulation::rk4_attempt() {
  Particles& P = particles_;
  const std::size_t n = P.n_owned;
  Rk4Work& W = rk4_;
  {
    // The state the step starts from (a value set from outside since the last step): stage 1's
    // forces would carry a non-finite position to its partners.
    double probe = 0.0;
    const Vec3 *x = P.pos.data(), *v = P.vel.data(), *w = P.omega.data();
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : probe) if (threads_ > 1)
    for (std::size_t i = 0; i < n; ++i) {
      probe += (x[i].x + x[i].y + x[i].z) + (v[i].x + v[i].y + v[i].z) + (w[i].x + w[i].y + w[i].z);
    }
    if (!std::isfinite(probe)) stop_non_finite("position, velocity or angular velocity");
  }
  const double t0 = time_;
  // RK4 keeps every spring valid (its stages sum rates over all entries): zero the stale ones.
  history_.settle();
  std::vector<Vec3>& springs = history_.spring_vector();
  std::vector<Vec3>& wall_springs = wall_list_.spring_vector();
  // The springs before stage 1's resets too: a step started again must start from the same state
  // (the Coulomb reset is not idempotent: applied twice, it turns the spring toward v_t).
  reserve_with_headroom(W.spring0, springs.size());
  W.spring0.assign(springs.begin(), springs.end());
  reserve_with_headroom(W.wall_spring0, wall_springs.size());
  W.wall_spring0.assign(wall_springs.begin(), wall_springs.end());
  W.x0.assign(P.pos.begin(), P.pos.begin() + static_cast<long>(n));
  W.v0.assign(P.vel.begin(), P.vel.begin() + static_cast<long>(n));
  W.w0.assign(P.omega.begin(), P.omega.begin() + static_cast<long>(n));
  W.sum_x.assign(n, {});
  W.sum_v.assign(n, {});
  W.sum_w.assign(n, {});
  for (Rk4Work::StageArrays* s : {&W.pairs, &W.walls}) {
    const std::size_t m = s == &W.pairs ? springs.size() : wall_springs.size();
    reserve_with_headroom(s->slope, m);
    reserve_with_headroom(s->rate, m);
    reserve_with_headroom(s->sum, m);
    s->slope.assign(m, {});
    s->rate.assign(m, {});
    s->sum.assign(m, {});
  }
  static constexpr double c[4] = {0.0, 0.5, 0.5, 1.0};
  static constexpr double weight[4] = {1.0, 2.0, 2.0, 1.0};
  for (int stage = 0; stage < 4; ++stage) {
    const double h = c[stage] * opt_.dt;
    if (stage > 0) {
      double probe = 0.0;  // finite if and only if every stage position, velocity and spin is
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : probe)
      for (std::size_t i = 0; i < n; ++i) {
        if (!P.is_free(i)) continue;
        // The previous stage's derivatives: dx = v, dv = F/m, dω = M/J.
        const Vec3 kx = P.vel[i], kv = P.inv_mass[i] * P.force[i], kw = P.inv_inertia[i] * P.torque[i];
        P.pos[i] = W.x0[i] + h * kx;
        P.vel[i] = W.v0[i] + h * kv;
        P.omega[i] = W.w0[i] + h * kw;
        const Vec3 &x = P.pos[i], &v = P.vel[i], &w = P.omega[i];
        probe += (x.x + x.y + x.z) + (v.x + v.y + v.z) + (w.x + w.y + w.z);
      }
      // Before the list check: a non-finite position must not reach the rebuild's cell grid.
      if (!std::isfinite(probe)) stop_non_finite("position, velocity or angular velocity");
      move_prescribed(t0, h, &W.x0);
      move_walls(t0, h);
      if (needs_rebuild()) {
        // The stage's positions may meet a pair (or wall) the lists do not hold: start the step
        // again from its saved start (springs included), with lists built there.
        restore_step_start();
        rebuild();
        ++stage_rebuilds_;
        return false;
      }
      refresh_ghost_copies();
      W.pairs.slope.swap(W.pairs.rate);
      W.walls.slope.swap(W.walls.rate);
    }
    force_time_ = t0 + h;
    compute_forces(detail::StageSprings{springs.data(), W.pairs.slope.data(), W.pairs.rate.data(), h, stage == 0},
                   detail::StageSprings{wall_springs.data(), W.walls.slope.data(), W.walls.rate.data(), h, stage == 0});
    const double wgt = weight[stage];
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!P.is_free(i)) continue;
      W.sum_x[i] += wgt * P.vel[i];
      W.sum_v[i] += (wgt * P.inv_mass[i]) * P.force[i];
      W.sum_w[i] += (wgt * P.inv_inertia[i]) * P.torque[i];
    }
    for (Rk4Work::StageArrays* s : {&W.pairs, &W.walls}) {
      for (std::size_t k = 0; k < s->rate.size(); ++k) s->sum[k] += wgt * s->rate[k];
    }
  }
  const double sixth = opt_.dt / 6.0;
  double probe = 0.0;  // finite if and only if every new position, velocity and spin is
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : probe)
  for (std::size_t i = 0; i < n; ++i) {
    if (!P.is_free(i)) continue;
    P.pos[i] = W.x0[i] + sixth * W.sum_x[i];
    P.vel[i] = W.v0[i] + sixth * W.sum_v[i];
    P.omega[i] = W.w0[i] + sixth * W.sum_w[i];
    const Vec3 &x = P.pos[i], &v = P.vel[i], &w = P.omega[i];
    probe += (x.x + x.y + x.z) + (v.x + v.y + v.z) + (w.x + w.y + w.z);
  }
  for (std::size_t k = 0; k < springs.size(); ++k) springs[k] += sixth * W.pairs.sum[k];
  for (std::size_t k = 0; k < wall_springs.size(); ++k) wall_springs[k] += sixth * W.walls.sum[k];
  move_prescribed(t0, opt_.dt, &W.x0);
  move_walls(t0, opt_.dt);
  time_ = t0 + opt_.dt;
  ++step_;
  if (!std::isfinite(probe)) stop_non_finite("position, velocity or angular velocity");
  if (needs_rebuild()) {
    rebuild();
  } else {
    refresh_ghost_copies();
  }
  return true;
}

}  // namespace demix
