// Test 5: the combined 2-D model conserves mass with a divergence-free flow and no-flux walls,
// stays bounded, and reduces to the 1-D solver for fields uniform along one axis; the
// gravity-driven part [6.22] converges to the Gray–Thornton closed-form steady state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "demix/continuum/model1d.hpp"
#include "demix/continuum/model2d.hpp"

namespace dc = demix::continuum;

namespace {

constexpr double kWidth = 0.06, kRho = 1500.0, kA = 5.0, kB = 60.0, kD = 1e-5;

dc::Fields2D chute_fields(const dc::Grid2D& g, bool vortex, double u0) {
  dc::Fields2D f;
  const double dx = (g.x_max - g.x_min) / g.nx;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double y = g.x_min + (i + 0.5) * dx;
      f.sigma_k.push_back(kA * std::exp(kB * std::abs(y)));
      f.rho.push_back(kRho);
    }
  if (vortex) {
    // ψ = U L sin(πξ) sin(πζ): vanishes on every wall, so no mean flow crosses them.
    for (int k = 0; k <= g.nz; ++k)
      for (int i = 0; i <= g.nx; ++i) {
        const double xi = static_cast<double>(i) / g.nx, zeta = static_cast<double>(k) / g.nz;
        f.streamfunction.push_back(u0 * kWidth * std::sin(std::numbers::pi * xi) * std::sin(std::numbers::pi * zeta));
      }
  }
  return f;
}

}  // namespace

TEST(Continuum2D, ConservesMassAndStaysBoundedWithDivergenceFreeFlow) {
  // y–z cell with a vortex of 5 cm/s (faster than segregation), kinetic-stress segregation and
  // gravity segregation together; also the r–z (axisymmetric) geometry.
  for (const dc::Geometry geom : {dc::Geometry::planar, dc::Geometry::axisymmetric}) {
    dc::Grid2D g;
    g.geometry = geom;
    g.x_min = geom == dc::Geometry::planar ? -0.5 * kWidth : 0.01;
    g.x_max = g.x_min + kWidth;
    g.nx = 16;
    g.z_min = 0.0;
    g.z_max = 0.04;
    g.nz = 10;
    dc::Model2DParams p;
    p.q = 3.0 * kD * kRho / kA;
    p.diffusivity = kD;
    p.gravity_speed = dc::gray_thornton_speed(9.81, 0.4, 2000.0);
    const dc::Model2D m(g, chute_fields(g, true, 0.05), p);
    const std::vector<double> phi0(m.system().cells(), 0.5);
    const double m0 = dc::total_mass(m.system(), phi0);
    dc::IntegratorOptions opt;
    opt.dt_max = 0.1;
    dc::Integrator integ(m.system(), phi0, opt);
    double worst = 0, lo = 1, hi = 0;
    for (int frame = 1; frame <= 10; ++frame) {
      integ.advance_to(0.8 * frame);
      worst = std::max(worst, std::abs(dc::total_mass(m.system(), integ.phi()) - m0) / m0);
      for (const double v : integ.phi()) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    std::printf("2-D %s: mass drift %.3e, phi in [%.4f, %.4f]\n", geom == dc::Geometry::planar ? "y-z" : "r-z", worst,
                lo, hi);
    EXPECT_LT(worst, 1e-12);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
    EXPECT_GT(hi - lo, 0.1);  // it did segregate, against the stirring
  }
}

TEST(Continuum2D, UniformAlongZReducesToThe1DSolver) {
  // Fields depend on y only, no flow, no gravity: every z row must equal the 1-D solution.
  dc::Grid2D g;
  g.x_min = -0.5 * kWidth;
  g.x_max = 0.5 * kWidth;
  g.nx = 40;
  g.z_min = 0.0;
  g.z_max = 0.02;
  g.nz = 5;
  dc::Model2DParams p;
  p.q = 3.0 * kD * kRho / kA;
  p.diffusivity = kD;
  const dc::Model2D m2(g, chute_fields(g, false, 0.0), p);
  dc::Model1DParams p1;
  p1.width = kWidth;
  p1.cells = 40;
  p1.q = p.q;
  p1.diffusivity = kD;
  const dc::Model1D m1(p1, dc::StressProfile::exponential(kA, kB, kRho));
  dc::IntegratorOptions opt;
  opt.dt_max = 0.05;
  dc::Integrator i2(m2.system(), std::vector<double>(m2.system().cells(), 0.5), opt);
  i2.advance_to(4.0);
  const dc::Solution1D s1 = dc::solve(m1, std::vector<double>(40, 0.5), {4.0}, opt);
  double diff = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) diff = std::max(diff, std::abs(i2.phi()[m2.index(i, k)] - s1.phi[0][i]));
  std::printf("2-D vs 1-D (uniform in z): max difference %.3e, segregation index %.3f\n", diff,
              dc::segregation_index(s1.phi[0]));
  EXPECT_LT(diff, 1e-11);
  EXPECT_GT(dc::segregation_index(s1.phi[0]), 0.2);
}

TEST(Continuum2D, GravityOnlyReducesTo1DGrayThorntonAlongZ) {
  // Uniform σ^k, gravity segregation: every column is the 1-D model along z with drift s_g.
  dc::Grid2D g;
  g.x_min = -0.01;
  g.x_max = 0.01;
  g.nx = 3;
  g.z_min = 0.0;
  g.z_max = 0.03;
  g.nz = 30;
  dc::Fields2D f;
  f.sigma_k.assign(90, 2.0);
  f.rho.assign(90, kRho);
  dc::Model2DParams p;
  p.diffusivity = kD;
  p.gravity_speed = dc::gray_thornton_speed(9.81, 0.3, 3000.0);
  const dc::Model2D m2(g, f, p);
  dc::Model1DParams p1;
  p1.width = 0.03;
  p1.cells = 30;
  p1.diffusivity = kD;
  p1.drift = p.gravity_speed;
  const dc::Model1D m1(p1, dc::StressProfile::exponential(2.0, 0.0, kRho));
  dc::IntegratorOptions opt;
  opt.dt_max = 0.1;
  dc::Integrator i2(m2.system(), std::vector<double>(90, 0.5), opt);
  i2.advance_to(10.0);
  const dc::Solution1D s1 = dc::solve(m1, std::vector<double>(30, 0.5), {10.0}, opt);
  double diff = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) diff = std::max(diff, std::abs(i2.phi()[m2.index(i, k)] - s1.phi[0][k]));
  EXPECT_LT(diff, 1e-11);
  EXPECT_GT(s1.phi[0].back(), s1.phi[0].front() + 0.3);  // large particles rise [6.22]
}

TEST(Continuum2D, GrayThorntonSteadyStateConvergesAtSecondOrder) {
  // [6.22] with R^{p,l} − 1 = φ^s and no flux at z = 0, H: D φ' = s_g φ(1−φ), so
  // φ(z) = 1/(1 + exp(−(s_g/D)(z − z_0))), with z_0 fixed by mass (for φ0 = 1/2, z_0 = H/2).
  const double h_layer = 0.03, s_g = 2e-3;  // s_g H / D = 6
  std::vector<double> err;
  for (const int n : {25, 50, 100, 200}) {
    dc::Model1DParams p1;
    p1.width = h_layer;
    p1.cells = n;
    p1.diffusivity = kD;
    p1.drift = s_g;
    const dc::Model1D m(p1, dc::StressProfile::exponential(1.0, 0.0, kRho));
    const std::vector<double> phi = m.steady_state(0.5 * h_layer);
    double e = 0;
    for (int j = 0; j < n; ++j) e = std::max(e, std::abs(phi[j] - dc::logistic(s_g / kD * m.centres()[j])));
    err.push_back(e);
  }
  for (std::size_t i = 1; i < err.size(); ++i) {
    const double order = std::log2(err[i - 1] / err[i]);
    std::printf("Gray-Thornton steady N=%d: max error %.3e, order %.3f\n", 25 << i, err[i], order);
    EXPECT_GT(order, 1.9);
    EXPECT_LT(order, 2.1);
  }
}

TEST(Continuum2D, MobilityScalesDiffusionAndGravitySegregation) {
  // D(x) = D w(x), s_g(x) = s_g w(x) (model2d.hpp). w = 1 everywhere is the model without w; w = 0
  // over the left half freezes a non-uniform start there (no diffusion, no gravity drift; q = 0)
  // except next to the half with w > 0, while the right half diffuses and segregates.
  dc::Grid2D g;
  g.geometry = dc::Geometry::axisymmetric;
  g.x_min = 0.095;
  g.x_max = 0.145;
  g.nx = 10;
  g.z_min = 0.002;
  g.z_max = 0.014;
  g.nz = 4;
  dc::Fields2D f;
  f.sigma_k.assign(40, 1.0);
  f.rho.assign(40, 1500.0);
  dc::Model2DParams p;
  p.diffusivity = 2e-6;
  p.gravity_speed = 2e-4;
  std::vector<double> phi0(40);
  for (std::size_t c = 0; c < 40; ++c) phi0[c] = 0.3 + 0.4 * std::fmod(0.618034 * static_cast<double>(c), 1.0);
  dc::IntegratorOptions opt;
  opt.dt_max = 0.5;
  auto run = [&](const dc::Fields2D& fields) {
    const dc::Model2D m(g, fields, p);
    dc::Integrator integ(m.system(), phi0, opt);
    integ.advance_to(20.0);
    return integ.phi();
  };
  const std::vector<double> plain = run(f);
  dc::Fields2D ones = f;
  ones.mobility.assign(40, 1.0);
  const std::vector<double> with_ones = run(ones);
  dc::Fields2D half = f;
  half.mobility.assign(40, 1.0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx / 2; ++i) half.mobility[static_cast<std::size_t>(k * g.nx + i)] = 0.0;
  const std::vector<double> frozen = run(half);
  double worst_ones = 0, worst_frozen = 0, moved_right = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const auto c = static_cast<std::size_t>(k * g.nx + i);
      worst_ones = std::max(worst_ones, std::abs(with_ones[c] - plain[c]));
      if (i < g.nx / 2 - 1) worst_frozen = std::max(worst_frozen, std::abs(frozen[c] - phi0[c]));
      if (i >= g.nx / 2) moved_right = std::max(moved_right, std::abs(frozen[c] - phi0[c]));
    }
  std::printf("mobility: w = 1 vs none %.2e; frozen half changed by %.2e, sheared half by %.3f\n", worst_ones,
              worst_frozen, moved_right);
  EXPECT_LT(worst_ones, 1e-14);
  EXPECT_LT(worst_frozen, 1e-13);
  EXPECT_GT(moved_right, 0.1);
}
