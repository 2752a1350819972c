// The fit of the combined 2-D model (fit2d.hpp): on synthetic r–z maps made by the 2-D solver
// (kinetic-stress segregation [6.16]/[7.1], gravity segregation [6.22], a divergence-free mean
// flow) plus white noise, the fit recovers q, D and s_g within the reported standard errors, and
// the block bootstrap agrees with them for uncorrelated noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "../support/temp_path.hpp"
#include "demix/continuum/fit2d.hpp"
#include "synthetic_map.hpp"

namespace dc = demix::continuum;

namespace {

using continuum_test::Normal;

/// An r–z cell like the split-bottom annulus (r 95–145 mm, z 2–14 mm): σ^k peaked at a shear band
/// that leans inward with height, ρ = 1500 kg/m³, and a slow vortex (ψ = 0 on every wall).
struct Case {
  dc::Grid2D grid;
  dc::Fields2D fields;
  Case(int nx, int nz, double u0) {
    grid.geometry = dc::Geometry::axisymmetric;
    grid.x_min = 0.095;
    grid.x_max = 0.145;
    grid.nx = nx;
    grid.z_min = 0.002;
    grid.z_max = 0.014;
    grid.nz = nz;
    const double dx = (grid.x_max - grid.x_min) / nx, dz = (grid.z_max - grid.z_min) / nz;
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const double r = grid.x_min + (i + 0.5) * dx, z = grid.z_min + (k + 0.5) * dz;
        const double band = 0.121 - 0.8 * (z - grid.z_min);
        fields.sigma_k.push_back(0.2 +
                                 2.0 * std::exp(-std::pow((r - band) / 0.008, 2)) * (1.0 + 30.0 * (z - grid.z_min)));
        fields.rho.push_back(1500.0);
      }
    for (int k = 0; k <= nz; ++k)
      for (int i = 0; i <= nx; ++i)
        fields.streamfunction.push_back(u0 * 0.12 * 0.01 * std::sin(std::numbers::pi * i / nx) *
                                        std::sin(std::numbers::pi * k / nz));
  }
};

dc::Map2D synthetic(const Case& c, const dc::Model2DParams& p, double noise, std::uint64_t seed, int frames,
                    double t_end, const dc::IntegratorOptions& opt) {
  dc::Map2D times;
  for (int k = 0; k < frames; ++k) times.times.push_back(t_end * (k + 0.5) / frames);
  const std::vector<double> phi0(static_cast<std::size_t>(c.grid.nx * c.grid.nz), 0.5);
  dc::Map2D m = dc::model_map2d(times, c.grid, c.fields, p, phi0, 0.0, opt);
  Normal normal(seed);
  for (auto& row : m.phi)
    for (double& v : row) v += noise * normal();
  return m;
}

}  // namespace

TEST(ContinuumFit2D, RecoversQDAndGravitySpeedWithinReportedErrors) {
  // Truth: q = 2e-3 s, D = 2e-6 m²/s, s_g = 2e-4 m/s (large grains rise); 10 × 5 cells, 12 frames
  // over 30 s (segregation time ≈ H / s_g ≈ 60 s, the band's q-driven drift ≈ q σ'/ρ ≈ 3e-4 m/s);
  // noise σ = 0.03, white.
  const Case c(10, 5, 2e-4);
  dc::Model2DParams truth;
  truth.q = 2e-3;
  truth.diffusivity = 2e-6;
  truth.gravity_speed = 2e-4;
  dc::IntegratorOptions opt;
  opt.dt_max = 0.5;
  const double noise = 0.03;
  for (int seed = 1; seed <= 2; ++seed) {
    const dc::Map2D data = synthetic(c, truth, noise, static_cast<std::uint64_t>(seed), 12, 30.0, opt);
    dc::Fit2DSetup s;
    s.grid = c.grid;
    s.fields = c.fields;
    s.q0 = 0.5 * truth.q;  // a factor 2 away
    s.d0 = 2.0 * truth.diffusivity;
    s.s0 = 0.5 * truth.gravity_speed;
    s.fit_gravity = true;
    s.phi0 = 0.5;
    s.integrator = opt;
    s.bootstrap = {seed == 1 ? 20 : 0, 0, 3};
    const dc::Fit2DResult r = dc::fit_map2d(data, s);
    ASSERT_TRUE(r.converged) << r.reason;
    EXPECT_EQ(r.reason, "");
    ASSERT_EQ(r.names.size(), 3U);
    const double want[3] = {truth.q, truth.diffusivity, truth.gravity_speed};
    for (std::size_t i = 0; i < 3; ++i) {
      std::printf("seed %d: %s = %.4e +- %.2e (truth %.3e)%s\n", seed, r.names[i].c_str(), r.values[i], r.std_errors[i],
                  want[i],
                  r.bootstrap.replicates > 0
                      ? (" (bootstrap: " + std::to_string(r.bootstrap.std_errors[i] / want[i]) + " relative)").c_str()
                      : "");
      // Within 3 standard errors (99.7 %), and the errors are informative (< 20 %).
      EXPECT_LT(std::abs(r.values[i] - want[i]), 3.0 * r.std_errors[i]) << r.names[i];
      EXPECT_LT(r.std_errors[i], 0.2 * want[i]) << r.names[i];
    }
    // The model is exact: the residual scatter is the noise; the uniform baseline is far worse.
    EXPECT_NEAR(r.residual_std, noise, 0.15 * noise);
    EXPECT_GT(r.baseline_rms, 2.0 * r.residual_rms);
    if (r.bootstrap.replicates > 0) {
      // White noise: the bootstrap spread estimates the same error as s² (JᵀJ)⁻¹, up to the
      // sampling error of 20 replicates (≈ 16 %) and of the block structure; within a factor 1.6.
      EXPECT_EQ(r.bootstrap.replicates, 20);
      EXPECT_LT(std::abs(r.bootstrap.lag1), 0.2);
      for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_GT(r.bootstrap.std_errors[i], r.std_errors[i] / 1.6) << r.names[i];
        EXPECT_LT(r.bootstrap.std_errors[i], r.std_errors[i] * 1.6) << r.names[i];
      }
    }
  }
}

/// A map that does not evolve: the first frame is `pattern` (per cell), every later one the same
/// plus white noise — a bed that segregated before the window, so the map carries no segregation,
/// gravity or diffusion signal.
dc::Map2D static_map(const std::vector<double>& pattern, double noise, std::uint64_t seed, int frames, double t_end) {
  dc::Map2D m;
  Normal normal(seed);
  for (int k = 0; k < frames; ++k) {
    m.times.push_back(t_end * (k + 0.5) / frames);
    std::vector<double> row = pattern;
    if (k > 0)
      for (double& v : row) v += noise * normal();
    m.phi.push_back(row);
  }
  return m;
}

// A gravity fit (--fit-gravity) of a map that carries no gravity signal — an
// r–z map that stays exactly as its first frame shows it (large grains inside the band's radius,
// small ones outside: a bed that segregated before the window). Started from the first frame, the
// best model is no evolution at all: q, s_g → 0 and D → 0 (any diffusion blurs the step). D is
// fitted as ln D, so the optimiser drives D towards 0 (2.7e-25 m²/s was reported as a converged
// fit with null errors). Not a result: converged = false, the reason says D is at its lower bound,
// values and errors are NaN, no bootstrap replicates are drawn; the raw optimum is kept.
TEST(ContinuumFit2D, GravityFitOfAMapWithoutSignalIsNotAResult) {
  const Case c(10, 5, 0.0);
  std::vector<double> pattern;
  for (int k = 0; k < c.grid.nz; ++k)
    for (int i = 0; i < c.grid.nx; ++i) pattern.push_back(i < 5 ? 0.7 : 0.3);
  const dc::Map2D data = static_map(pattern, 0.0, 5, 12, 30.0);
  dc::Fit2DSetup s;
  s.grid = c.grid;
  s.fields = c.fields;
  s.q0 = 1e-3;
  s.d0 = 2e-6;
  s.s0 = 1e-4;
  s.fit_gravity = true;
  s.from_first_frame = true;
  s.integrator.dt_max = 0.5;
  s.bootstrap = {5, 0, 1};
  const dc::Fit2DResult r = dc::fit_map2d(data, s);
  std::printf("static map: raw q = %.4g s, D = %.4g m^2/s, s_g = %.4g m/s; converged %d: %s\n", r.raw_values[0],
              r.raw_values[1], r.raw_values[2], r.converged, r.reason.c_str());
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.reason.find("D = "), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("at its lower bound"), std::string::npos) << r.reason;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isnan(r.values[i])) << r.names[i];
    EXPECT_TRUE(std::isnan(r.std_errors[i])) << r.names[i];
  }
  EXPECT_LT(r.raw_values[1], 1e-12);
  EXPECT_EQ(r.bootstrap.replicates, 0);  // no spread of a non-result
}

TEST(ContinuumFit2D, ShearRateOfAGridMap) {
  // u_θ = Ω r (rigid rotation) has no shear; u_θ = c r² (ω = c r) has γ̇ = r ∂ω/∂r = c r, exact
  // for central differences of a linear ω; ω varying along z adds r ∂ω/∂z in quadrature.
  const std::filesystem::path dir = demix::test_support::unique_temp_path("demix_continuum_fit2d_test");
  std::filesystem::create_directories(dir);
  const double c = 40.0, omega = 1.0, a = 3.0;
  for (int kind = 0; kind < 3; ++kind) {
    const std::string path = (dir / ("grid" + std::to_string(kind) + ".csv")).string();
    {
      std::ofstream out(path);
      out << "t,r_lo,r_hi,r_center,z_lo,z_hi,z_center,f_mix,u_theta\n";
      for (int w = 0; w < 2; ++w)
        for (int i = 0; i < 5; ++i)
          for (int k = 0; k < 3; ++k) {
            const double r = 0.1 + 0.01 * (i + 0.5), z = 0.004 * (k + 0.5);
            const double u = kind == 0 ? omega * r : kind == 1 ? c * r * r : (c * r + a * z) * r;
            out << w + 0.5 << ',' << r - 0.005 << ',' << r + 0.005 << ',' << r << ',' << 0.004 * k << ','
                << 0.004 * (k + 1) << ',' << z << ",0.6," << u << '\n';
          }
    }
    const dc::GridMapLayout layout = dc::grid_map_layout(path);
    ASSERT_EQ(layout.grid.nx, 5);
    ASSERT_EQ(layout.grid.nz, 3);
    const std::vector<double> rate = dc::shear_rate_from_grid_map(path, layout);
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 5; ++i) {
        const double r = 0.1 + 0.01 * (i + 0.5);
        const double want = kind == 0 ? 0.0 : kind == 1 ? c * r : r * std::hypot(c, a);
        EXPECT_NEAR(rate[static_cast<std::size_t>(k * 5 + i)], want, 1e-9) << kind;
      }
  }
}
