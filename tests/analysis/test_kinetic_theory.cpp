// Kinetic-theory prediction [4.1]–[4.14] (SPEC §3.4) on a hand-computed two-species case.
//
// The case: glass (ρ = 2520 kg/m³) spheres of radii r_i = 1 mm and r_k = 1.5 mm, f_i = 0.3,
// f_k = 0.2, kinematic temperatures T_i = 2e-4 and T_k = 1e-4 m²/s², e = 0.9. The literal
// reference values below were computed with an independent script (python3, not this code) that
// writes the same equations differently: diameters instead of radii, Boublik–Mansoori with
// ξ_2 = (π/6) Σ n d² and 3, 2 as coefficients, pressures as (n_i + K_ii) T_Di + K_ik (m_i T_Dk +
// m_k T_Di)/(m_i + m_k), d_P with both sides multiplied by P_i, and complex-step derivatives for
// the profile case. Some values are also derived by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "demix/analysis/kinetic_theory.hpp"

using namespace demix::analysis::kinetic;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 2520.0;

Pair glass_pair() {
  Pair p;
  p.ri = 1.0e-3;
  p.rk = 1.5e-3;
  p.mi = kRho * 4.0 / 3.0 * kPi * p.ri * p.ri * p.ri;
  p.mk = kRho * 4.0 / 3.0 * kPi * p.rk * p.rk * p.rk;
  p.e = 0.9;
  return p;
}

void expect_rel(double got, double want, double tol = 1e-12) {
  EXPECT_NEAR(got, want, tol * std::abs(want)) << "got " << got << ", want " << want;
}

}  // namespace

TEST(KineticTheory, EachEquationOnTheHandCase) {
  const Pair p = glass_pair();
  expect_rel(p.mi, 1.0555751316061707e-05);
  expect_rel(p.mk, 3.562566069170826e-05);
  // [4.1] T_D = m T.
  expect_rel(dynamic_temperature(p.mi, 2e-4), 2.1111502632123414e-09);
  // n = f/(4π r³/3).
  expect_rel(number_density(0.3, p.ri), 71619724.3913529);
  expect_rel(number_density(0.2, p.rk), 14147106.052612921);
  const State s = local_state(p, 0.3, 0.2, 2e-4, 1e-4);
  expect_rel(s.ni, 71619724.3913529);
  expect_rel(s.nk, 14147106.052612921);
  expect_rel(s.TDi, 2.1111502632123414e-09);
  expect_rel(s.TDk, 3.562566069170826e-09);
  expect_rel(s.TD, 2.350559055947762e-09);
  EXPECT_NEAR(s.ni * s.dTDi + s.nk * s.dTDk, 0.0, 1e-12 * s.n * s.TD);  // Σ n_i ΔT_Di = 0
  // ξ = 2π(n_i r_i² + n_k r_k²)/3 = (f_i/r_i + f_k/r_k)/2 = (300 + 133.33…)/2 = 216.666… 1/m (by hand).
  expect_rel(s.xi, 216.66666666666666);
  expect_rel(xi(s.ni, p.ri, s.nk, p.rk), 650.0 / 3.0);
  // [4.4] (corrected third term) g_ii: r_i r_i/r_ii = 0.5 mm, aξ = 0.108333…, 1/(1−f) = 2:
  // 2 + 6·0.108333/0.25 + 8·0.0117361/0.125 = 2 + 2.6 + 0.751111 = 5.351111… (by hand).
  expect_rel(s.gii, 5.351111111111111);
  expect_rel(s.gkk, 7.59);    // a = 0.75 mm, aξ = 0.1625: 2 + 3.9 + 1.69 (by hand)
  expect_rel(s.gik, 6.2016);  // a = 0.6 mm, aξ = 0.13: 2 + 3.12 + 1.0816 (by hand)
  expect_rel(radial_distribution(p.ri, p.rk, 0.5, 650.0 / 3.0), 6.2016);
  // The printed third term 8 r_i r_k/r_ik² ξ²/(1−f)³ would add 8 · 0.24 · 46944/0.125 ≈ 7.2e5, not 1.08.
  // [4.3] K_ik = (π/3) g_ik r_ik³ n_i n_k (1 + e).
  expect_rel(s.Kii, 436899417.3804238);
  expect_rel(s.Kkk, 81606166.55389237);
  expect_rel(s.Kik, 195346777.15099236);
  expect_rel(collision_factor(6.2016, p.ri, p.rk, s.ni, s.nk, 0.9), 195346777.15099236);
  // [4.2] partial pressures (default form: the mixture T_D), Pa.
  expect_rel(s.Pi, 1.5507734400000004);
  expect_rel(s.Pk, 0.8183404800000003);
  // [4.2] as SPEC prints it (the species' own T_Di).
  Pair lit = p;
  lit.form = PressureForm::literal;
  const State sl = local_state(lit, 0.3, 0.2, 2e-4, 1e-4);
  expect_rel(sl.Pi, 1.3822617501030932);
  expect_rel(sl.Pk, 1.1711557818556704);
  // [4.12] D_ik, m²/s.
  expect_rel(s.Dik, 8.048366553770075e-07);
  // [4.14a–c], [4.13], [4.11] for given gradients ∇P_i = 300, ∇P_k = −100 Pa/m, ∇T_D = 2e-4 J/m,
  // ∇n_i = 5e7, ∇n_k = −2e7 1/m⁴.
  const double dP = driving_pressure(s.Pi, s.Pk, 3.0e2, -1.0e2, s.n, s.TD);
  const double dT = driving_temperature(s.Kik, s.n, s.TD, p.mi, p.mk, 2.0e-4);
  const double dn = driving_density(s.Kik, s.n, s.ni, s.nk, 5.0e7, -2.0e7);
  expect_rel(dP, 838.7107989181998);
  expect_rel(dT, -105203.76320489949);
  expect_rel(dn, -4.8100504080922635);
  const double d = driving_force(dP, dT, dn);
  expect_rel(d, -104369.86245638938);
  expect_rel(relative_velocity(s.ni, s.nk, s.Dik, d), 0.6098476094304367);
}

// The same case as a profile f_i = 0.3 + 2x, f_k = 0.2 − x, T_i = 2e-4 (1 + 10x),
// T_k = 1e-4 (1 + 5x) on a fine grid: at x = 0 the finite-difference gradients give the driving
// forces and v_i − v_k of the reference (complex-step derivatives) to O(h²).
TEST(KineticTheory, ProfilePredictionMatchesReference) {
  const Pair p = glass_pair();
  std::vector<double> x, fi, fk, Ti, Tk;
  for (int j = -50; j <= 50; ++j) {
    const double xx = 1e-4 * j;
    x.push_back(xx);
    fi.push_back(0.3 + 2 * xx);
    fk.push_back(0.2 - xx);
    Ti.push_back(2e-4 * (1 + 10 * xx));
    Tk.push_back(1e-4 * (1 + 5 * xx));
  }
  const Prediction pr = predict(p, x, fi, fk, Ti, Tk);
  const std::size_t mid = 50;
  expect_rel(pr.dP[mid], 36.79275749434625, 1e-5);
  expect_rel(pr.dT[mid], -9.591956849824633, 1e-5);
  expect_rel(pr.dn[mid], -26.57257731958763, 1e-5);
  expect_rel(pr.v_rel[mid], -3.6707961846698445e-06, 1e-4);
  std::printf("profile: v_i - v_k = %.6e m/s (reference -3.670796e-06)\n", pr.v_rel[mid]);
  // Ends use one-sided differences and stay defined; a gap (f_k = 0) is NaN and its neighbours
  // fall back to one-sided differences.
  EXPECT_TRUE(std::isfinite(pr.v_rel.front()));
  EXPECT_TRUE(std::isfinite(pr.v_rel.back()));
  fk[20] = 0.0;
  const Prediction gap = predict(p, x, fi, fk, Ti, Tk);
  EXPECT_TRUE(std::isnan(gap.v_rel[20]));
  EXPECT_TRUE(std::isfinite(gap.v_rel[19]));
  EXPECT_TRUE(std::isfinite(gap.v_rel[21]));
}

TEST(KineticTheory, GradientIsExactForQuadraticsOnUnevenGrids) {
  const std::vector<double> x{0.0, 0.1, 0.25, 0.3, 0.6};
  std::vector<double> y;
  for (double v : x) y.push_back(3 * v * v - 2 * v + 1);
  const std::vector<double> g = gradient(x, y);
  for (std::size_t j = 1; j + 1 < x.size(); ++j) EXPECT_NEAR(g[j], 6 * x[j] - 2, 1e-12);
  EXPECT_NEAR(g[0], (y[1] - y[0]) / 0.1, 1e-12);  // one-sided at the ends
}

// Identical species (same radius, mass and temperature) at uniform composition: whatever the
// gradients of solids fraction and temperature, the pressure, temperature and density driving
// forces cancel and v_i − v_k = 0. With a composition gradient only ordinary diffusion remains:
// d_i = (n_k ∇n_i − n_i ∇n_k)/n² (derived by hand from [4.2]–[4.14] for equal species).
TEST(KineticTheory, IdenticalSpeciesHaveNoSegregationVelocity) {
  Pair p = glass_pair();
  p.rk = p.ri;
  p.mk = p.mi;
  std::vector<double> x, fi, fk, T;
  for (int j = 0; j < 21; ++j) {
    const double xx = 0.001 * j, f = 0.35 + 5 * xx + 40 * xx * xx;
    x.push_back(xx);
    fi.push_back(0.3 * f);
    fk.push_back(0.7 * f);
    T.push_back(1e-4 * std::exp(-10 * xx));
  }
  const Prediction pr = predict(p, x, fi, fk, T, T);
  for (std::size_t j = 0; j < x.size(); ++j) {
    EXPECT_NEAR(pr.v_rel[j], 0.0, 1e-15) << j;  // rounding: the flux scale here is ~1e-5 m/s
    EXPECT_NEAR(pr.dT[j], 0.0, 1e-12);
    // Not trivially zero: the pressure, temperature and densities do vary.
    EXPECT_GT(std::abs(pr.gradTD[j]), 5.0 * pr.state[j].TD);
    EXPECT_GT(std::abs(pr.gradPi[j]), 1.0 * pr.state[j].Pi);
    EXPECT_GT(std::abs(pr.gradni[j]), 1.0 * pr.state[j].ni);
  }
  // Not a zero by construction: unequal temperatures at uniform composition do drive a flux.
  std::vector<double> T2 = T;
  for (double& v : T2) v *= 1.5;
  const Prediction hot = predict(p, x, fi, fk, T2, T);
  std::printf("identical species, T_i = 1.5 T_k: v_i - v_k = %.3e m/s\n", hot.v_rel[10]);
  EXPECT_GT(std::abs(hot.v_rel[10]), 1e-9);
  // A composition gradient at uniform f and T: the pure-diffusion limit.
  const std::vector<double> Tc(x.size(), 1e-4);
  std::vector<double> gi, gk;
  for (int j = 0; j < 21; ++j) {
    const double c = 0.3 + 4 * x[static_cast<std::size_t>(j)];
    gi.push_back(0.5 * c);
    gk.push_back(0.5 * (1 - c));
  }
  const Prediction diff = predict(p, x, gi, gk, Tc, Tc);
  const std::vector<double> gni = gradient(x, [&] {
    std::vector<double> v;
    for (double f : gi) v.push_back(number_density(f, p.ri));
    return v;
  }());
  const std::vector<double> gnk = gradient(x, [&] {
    std::vector<double> v;
    for (double f : gk) v.push_back(number_density(f, p.ri));
    return v;
  }());
  for (std::size_t j = 0; j < x.size(); ++j) {
    const State& s = diff.state[j];
    EXPECT_GT(std::abs(diff.v_rel[j]), 1e-6);
    expect_rel(diff.d[j], (s.nk * gni[j] - s.ni * gnk[j]) / (s.n * s.n), 1e-9);
  }
}
