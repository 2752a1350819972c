#include "demix/contact/restitution.hpp"

#include <fmt/format.h>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

#include "demix/core/error.hpp"

namespace demix {

namespace {

struct LawExponents {
  double a, b;
};

LawExponents exponents(ContactLaw law) {
  return law == ContactLaw::hertz_mindlin_tsuji ? LawExponents{1.5, 0.25} : LawExponents{1.0, 0.0};
}

}  // namespace

DimensionlessCollision dimensionless_collision(ContactLaw law, double alpha, bool clamp_normal) {
  const auto [a, b] = exponents(law);
  auto accel = [&](double s, double u) {
    const double sp = s > 0.0 ? s : 0.0;
    double f = -std::pow(sp, a) - alpha * std::pow(sp, b) * u;
    // Clamped normal force: never attractive, i.e. never accelerates the overlap (f > 0).
    if (clamp_normal && f > 0.0) f = 0.0;
    return f;
  };
  // Step 1e-4 t*: about 3e4 steps per contact; the result changes by < 1e-7 when halved.
  const double h = 1.0e-4;
  const double t_max = 200.0;
  double s = 0.0, u = 1.0, t = 0.0, s_max = 0.0;
  while (t < t_max) {
    const double k1s = u, k1u = accel(s, u);
    const double k2s = u + 0.5 * h * k1u, k2u = accel(s + 0.5 * h * k1s, u + 0.5 * h * k1u);
    const double k3s = u + 0.5 * h * k2u, k3u = accel(s + 0.5 * h * k2s, u + 0.5 * h * k2u);
    const double k4s = u + h * k3u, k4u = accel(s + h * k3s, u + h * k3u);
    const double s_new = s + h / 6.0 * (k1s + 2.0 * k2s + 2.0 * k3s + k4s);
    const double u_new = u + h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
    if (s_new <= 0.0 && t > 0.0) {
      // Separation between t and t + h: interpolate linearly in s.
      const double frac = s / (s - s_new);
      const double u_end = u + frac * (u_new - u);
      return {-u_end, t + frac * h, s_max};
    }
    s = s_new;
    u = u_new;
    t += h;
    if (s > s_max) s_max = s;
  }
  return {0.0, t_max, s_max};  // never separated within t_max: completely inelastic
}

double solve_alpha(ContactLaw law, double restitution, bool clamp_normal) {
  if (!(restitution > 0.0 && restitution <= 1.0)) {
    throw InputError(fmt::format("restitution coefficient {} is out of range; allowed: 0 < e <= 1", restitution));
  }
  if (restitution == 1.0) return 0.0;

  static std::mutex cache_mutex;
  static std::map<std::tuple<int, double, bool>, double> cache;
  const auto key = std::make_tuple(static_cast<int>(law), restitution, clamp_normal);
  {
    std::lock_guard lock(cache_mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }

  double lo = 0.0, hi = 0.05;
  while (dimensionless_collision(law, hi, clamp_normal).restitution > restitution) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1.0e3) throw InputError("cannot reach the requested restitution by damping");
  }
  for (int iter = 0; iter < 48 && hi - lo > 1e-12 * hi; ++iter) {
    const double mid = 0.5 * (lo + hi);
    if (dimensionless_collision(law, mid, clamp_normal).restitution > restitution) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const double alpha = 0.5 * (lo + hi);
  std::lock_guard lock(cache_mutex);
  cache[key] = alpha;
  return alpha;
}

CollisionScales collision_scales(ContactLaw law, double kn, double m_eff, double v_impact) {
  const double a = exponents(law).a;
  const double length = std::pow(m_eff * v_impact * v_impact / kn, 1.0 / (a + 1.0));
  return {length, length / v_impact};
}

}  // namespace demix
