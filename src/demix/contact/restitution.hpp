#pragma once
// The two-body normal collision in dimensionless form, and the damping prefactor alpha(e).
//
// With eta_n = alpha sqrt(m_eff k_n) [3.13c], the normal collision m δ'' = −k δ^a − η δ^b δ'
// becomes, in units δ* = (m v0²/k)^{1/(a+1)} and t* = δ*/v0,
//     s'' = −s^a − alpha s^b s',    s(0) = 0, s'(0) = 1,
// for both laws here (Hertz–Tsuji a = 3/2, b = 1/4; linear a = 1, b = 0). The restitution
// e = −s'(end) therefore depends on alpha alone, not on the impact speed, and alpha(e) is found
// by bisection on this ODE (integrated with RK4 at a step far below the contact time).
#include "demix/contact/laws.hpp"

namespace demix {

struct DimensionlessCollision {
  double restitution = 0.0;   ///< −s'(end)
  double contact_time = 0.0;  ///< duration of s > 0, in units t*
  double max_overlap = 0.0;   ///< largest s, in units δ*
};

/// Integrates the dimensionless normal collision for a given alpha.
DimensionlessCollision dimensionless_collision(ContactLaw law, double alpha, bool clamp_normal);

/// The alpha that gives restitution e (0 < e ≤ 1) under `law`; throws InputError otherwise.
double solve_alpha(ContactLaw law, double restitution, bool clamp_normal);

/// Length and time units δ*, t* of the dimensionless collision for stiffness k, mass m, speed v.
struct CollisionScales {
  double length, time;
};
CollisionScales collision_scales(ContactLaw law, double kn, double m_eff, double v_impact);

}  // namespace demix
