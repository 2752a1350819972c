// Diagnostics of the owned particles: energies, momentum, the contacts with their forces, and
// lookups for tests and analysis. None of these changes the state.
#include <algorithm>
#include <cmath>

#include "demix/engine/simulation.hpp"

namespace demix {

double Simulation::kinetic_energy() const {
  const Particles& P = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    if (P.is_free(i)) e += 0.5 * P.mass[i] * norm2(P.vel[i]);
  }
  return e;
}

double Simulation::rotational_energy() const {
  const Particles& P = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    if (P.is_free(i)) e += 0.5 * norm2(P.omega[i]) / P.inv_inertia[i];
  }
  return e;
}

double Simulation::gravitational_energy() const {
  const Particles& P = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    if (P.is_free(i)) e -= P.mass[i] * dot(gravity_, P.pos[i]);
  }
  return e;
}

Vec3 Simulation::momentum() const {
  const Particles& P = particles_;
  Vec3 m;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    if (P.is_free(i)) m += P.mass[i] * P.vel[i];
  }
  return m;
}

std::vector<ContactRecord> Simulation::contacts() const {
  const Particles& P = particles_;
  std::vector<ContactRecord> out;
  const std::size_t n = P.n_owned;
  // Velocity Verlet evaluates the forces at the step's final positions with the half-kicked
  // velocities: the forces it recorded there are the ones it applied (a re-evaluation with the
  // final velocities would differ in its damping and its Coulomb cap). RK4's forces of the final
  // state are those its next step starts from: they are evaluated here.
  const bool recorded = opt_.integrator == Integrator::velocity_verlet && applied_at_ == force_evaluations_ &&
                        applied_pair_.size() == list_.size() && applied_wall_.size() == wall_list_.size();
  const bool rk4 = opt_.integrator == Integrator::rk4;
  with_contact_law(model_.law, [&](auto law) {
    using Law = decltype(law);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t k = list_.first[i]; k < list_.first[i + 1]; ++k) {
        const std::size_t j = list_.other[k];
        const Vec3 d = P.pos[j] - P.pos[i];
        const double rsum = P.radius[i] + P.radius[j];
        if (norm2(d) >= rsum * rsum) continue;
        const double dist = norm(d);
        const Vec3 nrm = d / dist;
        const double delta = rsum - dist;
        const Vec3 vrel =
            (P.vel[j] + cross(P.omega[j], -P.radius[j] * nrm)) - (P.vel[i] + cross(P.omega[i], P.radius[i] * nrm));
        // Force with the stored spring (already advanced this step), unless recorded. RK4's stored
        // spring may overshoot the Coulomb limit within a sliding step (its next step starts from
        // the spring after the reset): it reports the reset one, as its next step uses it.
        Vec3 force, spring = history_.spring(k);
        if (rk4) spring = rotate_spring_into_plane(spring, nrm);  // as its next stage 1 does
        if (recorded) {
          force = applied_pair_[k];
        } else {
          const ContactForce c = evaluate_contact<Law>(params(i, j), delta, nrm, vrel, spring, model_.clamp_normal);
          force = c.force;
          if (rk4) spring = c.spring;
        }
        out.push_back(
            {P.id[i], P.id[j], i, j, delta, nrm, force, P.pos[i] + (P.radius[i] - 0.5 * delta) * nrm, d, spring});
      }
      for (std::size_t w = 0; w < walls_.size(); ++w) {
        const WallContact g = walls_.contact(w, P.pos[i], P.radius[i]);
        if (g.overlap <= 0.0 || !P.is_free(i)) continue;
        const int mo = walls_.motion(w);
        const Vec3 v_wall = mo >= 0 ? motions_[static_cast<std::size_t>(mo)].velocity_at(g.point, time_) : Vec3{};
        const Vec3 vrel = v_wall - (P.vel[i] + cross(P.omega[i], P.radius[i] * g.normal));
        const long entry = wall_list_.entry(i, w);
        Vec3 s = entry >= 0 ? wall_list_.spring(static_cast<std::uint32_t>(entry)) : Vec3{};
        Vec3 force;
        if (recorded && entry >= 0) {
          force = applied_wall_[static_cast<std::size_t>(entry)];
        } else {
          const PairParams pp = wall_pair_params(model_, P, i, wall_slot_[w]);
          const ContactForce c = evaluate_contact<Law>(pp, g.overlap, g.normal, vrel, s, model_.clamp_normal);
          force = c.force;
          if (rk4) s = c.spring;
        }
        out.push_back({P.id[i], -1 - static_cast<std::int64_t>(w), i, i, g.overlap, g.normal, force, g.point,
                       g.point - P.pos[i], s});
      }
    }
  });
  return out;
}

std::size_t Simulation::contact_count() const {
  // A pair through a periodic image is listed by both owners: counted once, from the lower id.
  std::size_t count = 0;
  for (const ContactRecord& c : contacts()) count += c.id_j < 0 || c.j < particles_.n_owned || c.id_i < c.id_j;
  return count;
}

double Simulation::max_overlap() const {
  double m = 0.0;
  for (const ContactRecord& c : contacts()) m = std::max(m, c.overlap);
  return m;
}

double Simulation::elastic_energy() const {
  const Particles& P = particles_;
  double e = 0.0;
  const std::vector<ContactRecord> all = contacts();
  with_contact_law(model_.law, [&](auto law) {
    using Law = decltype(law);
    for (const ContactRecord& c : all) {
      const bool wall = c.id_j < 0;
      const PairParams pp =
          wall ? wall_pair_params(model_, P, c.i, wall_slot_[static_cast<std::size_t>(-1 - c.id_j)]) : params(c.i, c.j);
      // A pair with a ghost is listed by both owners: count each half.
      const double share = (!wall && c.j >= P.n_owned) ? 0.5 : 1.0;
      e += share * Law::stored_energy(pp.kn, pp.kt, c.overlap, norm2(c.spring));
    }
  });
  return e;
}

Vec3 Simulation::spring_between(std::int64_t id_a, std::int64_t id_b) const {
  const Particles& P = particles_;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    for (std::uint32_t k = list_.first[i]; k < list_.first[i + 1]; ++k) {
      const std::int64_t a = P.id[i], b = P.id[list_.other[k]];
      if (a == id_a && b == id_b) return history_.spring(k);
      if (a == id_b && b == id_a) return -history_.spring(k);
    }
  }
  return {};
}

long Simulation::local_index(std::int64_t id) const {
  for (std::size_t i = 0; i < particles_.n_owned; ++i) {
    if (particles_.id[i] == id) return static_cast<long>(i);
  }
  return -1;
}

}  // namespace demix
