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
#include <cstdint>
#include <stdexcept>
#include <utility>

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
  Vec3 force;         ///< total contact force on i (normal + tangential)
  Vec3 tangential;    ///< tangential part of it (its torque arm is the branch vector)
  Vec3 spring;        ///< tangential spring after the Coulomb reset
  double normal = 0;  ///< signed normal component F_n·n; negative = repulsive (pushes i away)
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
  /// Energy stored at overlap d with spring ξ (|ξ|² = spring2): (2/5) k_n d^{5/2} + ½ k_t d^{1/2} |ξ|².
  static double stored_energy(double kn, double kt, double d, double spring2) {
    const double en = 0.4 * kn * d * d * std::sqrt(d);
    const double et = 0.5 * kt * std::sqrt(d) * spring2;
    return en + et;
  }
};

struct LinearSpringDashpot {
  static constexpr ContactLaw kind = ContactLaw::linear_spring_dashpot;
  static OverlapPowers powers(double delta) { return {delta, 1.0, 1.0}; }
  /// ½ k_n d² + ½ k_t |ξ|².
  static double stored_energy(double kn, double kt, double d, double spring2) {
    const double en = 0.5 * kn * d * d;
    const double et = 0.5 * kt * spring2;
    return en + et;
  }
};

/// One contact, component-wise: the inputs of the law after the geometry and the spring update.
struct LawInput {
  double delta;                     ///< normal overlap δ > 0 [3.9], m
  double nx, ny, nz;                ///< unit normal from i to j
  double vn;                        ///< v_rel · n [3.10], m/s
  double vtx, vty, vtz;             ///< tangential relative velocity v_t = v_rel − (v_rel·n) n
  double xx, xy, xz;                ///< tangential spring ξ in the tangent plane (rotated, advanced) [3.12]
  double kn, kt, eta_n, eta_t, mu;  ///< PairParams
};

/// What the law gives for it.
struct LawOutput {
  double fx, fy, fz;     ///< total contact force on i
  double ftx, fty, ftz;  ///< its tangential part (torque arm: the branch vector)
  double sx, sy, sz;     ///< tangential spring after the Coulomb reset
  double fn;             ///< signed normal component F_n·n; negative = repulsive
  bool sliding;
};

/// The contact law [3.7, 3.8] for one overlapping contact, over doubles and without branches
/// (selects only), so that the batched pair loop vectorises it (engine/pair_batch.hpp) and the
/// wall loop calls it one contact at a time: both run the same operations in the same order.
/// This is the only place where the law's forces are written; a law is a struct with powers().
/// clamp: never let the normal force attract (F_n·n ≤ 0); the default is off, as in [3.14].
template <class Law>
inline LawOutput contact_law(const LawInput& in, bool clamp) {
  const OverlapPowers w = Law::powers(in.delta);
  LawOutput out;
  double fn = -in.kn * w.elastic_n + in.eta_n * w.damping * in.vn;
  fn = (clamp && fn > 0.0) ? 0.0 : fn;
  const double kt_eff = in.kt * w.elastic_t;
  const double dmp = in.eta_t * w.damping;
  double ftx = kt_eff * in.xx + dmp * in.vtx;
  double fty = kt_eff * in.xy + dmp * in.vty;
  double ftz = kt_eff * in.xz + dmp * in.vtz;
  // Coulomb cap |F_t| ≤ μ|F_n|, and the spring reset k_t δ^c |ξ| = μ|F_n| along the capped force.
  const double cap = in.mu * std::fabs(fn);
  const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
  const bool sliding = ft2 > cap * cap;
  const double scale = cap / std::sqrt(sliding ? ft2 : 1.0);
  ftx = sliding ? ftx * scale : ftx;
  fty = sliding ? fty * scale : fty;
  ftz = sliding ? ftz * scale : ftz;
  const bool soft = !(kt_eff > 0.0);
  const double kdiv = soft ? 1.0 : kt_eff;
  out.sx = sliding ? (soft ? 0.0 : ftx / kdiv) : in.xx;
  out.sy = sliding ? (soft ? 0.0 : fty / kdiv) : in.xy;
  out.sz = sliding ? (soft ? 0.0 : ftz / kdiv) : in.xz;
  out.fx = fn * in.nx + ftx;
  out.fy = fn * in.ny + fty;
  out.fz = fn * in.nz + ftz;
  out.ftx = ftx, out.fty = fty, out.ftz = ftz;
  out.fn = fn;
  out.sliding = sliding;
  return out;
}

/// Keeps the stored spring (sx, sy, sz) in the current tangent plane of n: removes its normal
/// component and restores its length (the contact rotated; the spring rotates with it). A zero
/// spring (a new contact) stays as it is; one along n becomes zero. Without branches (see
/// contact_law).
inline void rotate_into_tangent_plane(double sx, double sy, double sz, double nx, double ny, double nz, double& ox,
                                      double& oy, double& oz) {
  const double len2 = sx * sx + sy * sy + sz * sz;
  const double sn = sx * nx + sy * ny + sz * nz;
  const double px = sx - sn * nx, py = sy - sn * ny, pz = sz - sn * nz;
  const double p2 = px * px + py * py + pz * pz;
  const double grow = std::sqrt(len2 / (p2 > 0.0 ? p2 : 1.0));
  const bool fresh = len2 == 0.0;
  ox = fresh ? sx : (p2 == 0.0 ? 0.0 : px * grow);
  oy = fresh ? sy : (p2 == 0.0 ? 0.0 : py * grow);
  oz = fresh ? sz : (p2 == 0.0 ? 0.0 : pz * grow);
}

/// contact_law on vectors: the law for an overlapping contact (delta > 0) with relative velocity
/// v_rel and the spring xi already rotated into the tangent plane.
template <class Law>
inline ContactForce evaluate_contact(const PairParams& p, double delta, const Vec3& n, const Vec3& v_rel,
                                     const Vec3& xi, bool clamp_normal) {
  const double vn = dot(v_rel, n);
  const Vec3 vt = v_rel - vn * n;
  const LawOutput o = contact_law<Law>(
      {delta, n.x, n.y, n.z, vn, vt.x, vt.y, vt.z, xi.x, xi.y, xi.z, p.kn, p.kt, p.eta_n, p.eta_t, p.mu}, clamp_normal);
  return {{o.fx, o.fy, o.fz}, {o.ftx, o.fty, o.ftz}, {o.sx, o.sy, o.sz}, o.fn, o.sliding};
}

/// rotate_into_tangent_plane on vectors.
inline Vec3 rotate_spring_into_plane(const Vec3& xi, const Vec3& n) {
  Vec3 t;
  rotate_into_tangent_plane(xi.x, xi.y, xi.z, n.x, n.y, n.z, t.x, t.y, t.z);
  return t;
}

/// The laws the engine is compiled with, and the dispatch from ContactLaw to its struct. Adding a
/// law: a struct with `kind`, powers() and stored_energy(), an enumerator, and an entry here.
template <class... Laws>
struct LawList {};
using ContactLaws = LawList<HertzMindlinTsuji, LinearSpringDashpot>;

/// Calls f(Law{}) for the law struct of `kind` among `Laws` (once per force evaluation, never per
/// contact).
template <class F, class... Laws>
void with_contact_law(ContactLaw kind, F&& f, LawList<Laws...>) {
  const bool found = ((Laws::kind == kind ? (f(Laws{}), true) : false) || ...);
  if (!found) throw std::logic_error("contact law not compiled in (contact/laws.hpp ContactLaws)");
}
template <class F>
void with_contact_law(ContactLaw kind, F&& f) {
  with_contact_law(kind, std::forward<F>(f), ContactLaws{});
}

/// The deepest overlap of a force evaluation beyond a limit (Simulation::max_overlap_fraction).
struct DeepContact {
  double fraction = 0.0;              ///< overlap over the smaller radius (0: none)
  std::int64_t id_i = -1, id_j = -1;  ///< id_j = -1 - wall index for a wall
};

/// Tangential part of a relative velocity.
inline Vec3 tangential_part(const Vec3& v, const Vec3& n) { return v - dot(v, n) * n; }

}  // namespace demix
