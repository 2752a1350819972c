#pragma once
// Contact-law evaluators: parameters and contact kinematics in, force on particle i and the new
// tangential spring out. They know nothing about neighbour search, walls or integration.
//
// Conventions (SPEC §1.2–1.3): n is the unit normal from i to j (for a wall: from the particle
// towards the wall), delta = R_i + R_j − |x_j − x_i| > 0 the normal overlap [3.9], v_rel the
// velocity of j's contact point minus that of i's [3.10], xi the tangential spring
// delta_t = ∫ v_t dt [3.12], already rotated into the current tangent plane.
//
// General law [3.7, 3.8], force on i:
//   F_n = (−k_n δ^a + η_n δ^b (v_rel·n)) n
//   F_t =   k_t δ^c ξ + η_t δ^b v_t,     |F_t| ≤ μ |F_n|
// Hertz–Mindlin with Tsuji damping [3.14, 3.15]: a = 3/2, c = 1/2, b = 1/4.
// Linear spring–dashpot: a = 1, b = c = 0.
// When the Coulomb cap is active the spring is reset so that k_t δ^c |ξ| = μ|F_n| along F_t
// (otherwise the stored spring would release energy when sliding stops).
#include <cmath>

#include "demix/core/vec3.hpp"

namespace demix {

enum class ContactLaw { hertz_mindlin_tsuji, linear_spring_dashpot };

/// Coefficients of one contact (SI units; exponents depend on the law).
struct PairParams {
  double kn = 0.0;     ///< normal stiffness, N/m^a
  double kt = 0.0;     ///< tangential stiffness, N/m^(1+c)
  double eta_n = 0.0;  ///< normal damping, N s/m^(1+b)
  double eta_t = 0.0;  ///< tangential damping, N s/m^(1+b)
  double mu = 0.0;     ///< Coulomb friction coefficient
};

struct ContactForce {
  Vec3 force;        ///< total contact force on i (normal + tangential)
  Vec3 tangential;   ///< tangential part of it (its torque arm is the branch vector)
  Vec3 spring;       ///< tangential spring after the Coulomb reset
  double normal = 0; ///< signed normal component F_n·n; negative = repulsive (pushes i away)
  bool sliding = false;
};

/// Powers of the overlap used by a law: δ^a, δ^b, δ^c.
struct OverlapPowers {
  double elastic_n, damping, elastic_t;
};

struct HertzMindlinTsuji {
  static constexpr ContactLaw kind = ContactLaw::hertz_mindlin_tsuji;
  /// δ^{3/2}, δ^{1/4}, δ^{1/2} through square roots only.
  static OverlapPowers powers(double delta) {
    const double s = std::sqrt(delta);
    return {delta * s, std::sqrt(s), s};
  }
};

struct LinearSpringDashpot {
  static constexpr ContactLaw kind = ContactLaw::linear_spring_dashpot;
  static OverlapPowers powers(double delta) { return {delta, 1.0, 1.0}; }
};

/// Evaluates the law for an overlapping contact (delta > 0).
/// clamp_normal: never let the normal force attract (F_n·n ≤ 0); the default is off, as in [3.14].
template <class Law>
inline ContactForce evaluate_contact(const PairParams& p, double delta, const Vec3& n,
                                     const Vec3& v_rel, const Vec3& xi, bool clamp_normal) {
  const OverlapPowers w = Law::powers(delta);
  const double vn = dot(v_rel, n);
  const Vec3 vt = v_rel - vn * n;

  double fn = -p.kn * w.elastic_n + p.eta_n * w.damping * vn;
  if (clamp_normal && fn > 0.0) fn = 0.0;

  const double kt_eff = p.kt * w.elastic_t;
  Vec3 ft = kt_eff * xi + (p.eta_t * w.damping) * vt;
  Vec3 spring = xi;
  bool sliding = false;
  const double cap = p.mu * std::fabs(fn);
  const double ft2 = norm2(ft);
  if (ft2 > cap * cap) {
    sliding = true;
    const double scale = cap / std::sqrt(ft2);
    ft *= scale;
    // Spring reset: k_t δ^c |ξ| = μ|F_n| along the capped force.
    spring = kt_eff > 0.0 ? ft / kt_eff : Vec3{};
  }
  return {fn * n + ft, ft, spring, fn, sliding};
}

/// Keeps the stored spring in the current tangent plane: removes its normal component and
/// restores its length (the contact rotated; the spring rotates with it).
inline Vec3 rotate_spring_into_plane(const Vec3& xi, const Vec3& n) {
  const double len2 = norm2(xi);
  if (len2 == 0.0) return xi;  // a new contact: nothing to rotate
  Vec3 t = xi - dot(xi, n) * n;
  const double t2 = norm2(t);
  if (t2 == 0.0) return {};
  return t * std::sqrt(len2 / t2);
}

/// Tangential part of a relative velocity.
inline Vec3 tangential_part(const Vec3& v, const Vec3& n) { return v - dot(v, n) * n; }

}  // namespace demix
