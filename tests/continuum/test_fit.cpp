// Test 4: the least-squares fit of [7.1] recovers q and D from a synthetic space–time map made by
// the solver plus Gaussian noise, within the reported standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "../support/temp_path.hpp"
#include "demix/continuum/fit.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "synthetic_map.hpp"

namespace dc = demix::continuum;

namespace {

using continuum_test::kA;
using continuum_test::kB;
using continuum_test::kRho;
using continuum_test::kWidth;
using continuum_test::Normal;

dc::ConcentrationMap synthetic(double q, double d, double noise, std::uint64_t seed, int cells, int frames,
                               double t_end) {
  dc::IntegratorOptions opt;
  opt.dt_max = t_end / (frames - 1) / 20.0;
  dc::ConcentrationMap m = continuum_test::model_of(q, d, cells, frames, t_end, opt);
  Normal normal(seed);
  for (auto& row : m.phi)
    for (double& v : row) v = std::clamp(v + noise * normal(), 0.0, 1.0);
  return m;
}

}  // namespace

TEST(ContinuumFit, RecoversQAndDWithinReportedUncertainty) {
  // Truth: D = 1e-5 m²/s, q = 4.5e-3 s (κ = qA/(Dρ) = 1.5); 30 cells, 16 frames over 6 s, which
  // covers the transient (segregation time ≈ W/a ≈ 3 s). Noise σ = 0.02, like a DEM map's.
  const double q_true = 4.5e-3, d_true = 1e-5, noise = 0.02;
  int inside_2se = 0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    const dc::ConcentrationMap data = synthetic(q_true, d_true, noise, static_cast<std::uint64_t>(seed), 30, 16, 6.0);
    dc::FitSetup setup;
    setup.profile = dc::StressProfile::exponential(kA, kB, kRho);
    setup.q0 = 0.5 * q_true;  // start a factor 2 away in both
    setup.d0 = 2.0 * d_true;
    const dc::FitResult r = dc::fit_map(data, setup);
    ASSERT_TRUE(r.converged) << r.reason;
    EXPECT_EQ(r.reason, "");
    ASSERT_EQ(r.names[0], "q");
    const double q = r.values[0], d = r.values[1], sq = r.std_errors[0], sd = r.std_errors[1];
    std::printf("seed %d: q = %.5e ± %.2e (truth %.3e), D = %.5e ± %.2e (truth %.1e), s = %.4f, %d evals\n", seed, q,
                sq, q_true, d, sd, d_true, r.residual_std, r.evaluations);
    // Within 3 standard errors (a 99.7 % interval) each time, and the errors are informative.
    EXPECT_LT(std::abs(q - q_true), 3.0 * sq);
    EXPECT_LT(std::abs(d - d_true), 3.0 * sd);
    EXPECT_LT(sq / q_true, 0.1);
    EXPECT_LT(sd / d_true, 0.1);
    if (std::abs(q - q_true) < 2.0 * sq && std::abs(d - d_true) < 2.0 * sd) ++inside_2se;
    // The residual scatter estimates the noise level (the model is exact), up to clamping.
    EXPECT_NEAR(r.residual_std, noise, 0.15 * noise);
    // The residual map is data − model.
    EXPECT_DOUBLE_EQ(r.residual.phi[5][7], data.phi[5][7] - r.model.phi[5][7]);
  }
  EXPECT_GE(inside_2se, seeds - 1);
}

TEST(ContinuumFit, ReadsTheSolverMapFormatBack) {
  const dc::ConcentrationMap m = synthetic(4.5e-3, 1e-5, 0.0, 1, 8, 3, 2.0);
  const std::string path = demix::test_support::unique_temp_path("demix_continuum_map_test").string() + ".csv";
  demix::write_file_atomically(path, dc::map_csv(m));
  const dc::ConcentrationMap back = dc::read_map(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.times, m.times);
  ASSERT_EQ(back.y, m.y);
  EXPECT_EQ(back.phi, m.phi);  // 17 significant digits round-trip exactly
}

TEST(ContinuumFit, NoiseFreeMapGivesTheTruth) {
  const dc::ConcentrationMap data = synthetic(4.5e-3, 1e-5, 0.0, 1, 20, 10, 6.0);
  dc::FitSetup setup;
  setup.profile = dc::StressProfile::exponential(kA, kB, kRho);
  setup.q0 = 3e-3;
  setup.d0 = 2e-5;
  const dc::FitResult r = dc::fit_map(data, setup);
  EXPECT_NEAR(r.values[0], 4.5e-3, 1e-9);
  EXPECT_NEAR(r.values[1], 1e-5, 1e-11);
  EXPECT_LT(r.residual_std, 1e-9);
}

TEST(ContinuumFit, StartsFromTheFirstFrame) {
  // A map whose first frame (at t = 0.5 s) is not uniform: started from that frame, the fit
  // recovers q and D exactly and leaves the first frame out of the residual.
  dc::ConcentrationMap grid;
  for (int k = 0; k < 10; ++k) grid.times.push_back(0.5 + 0.5 * k);
  const int cells = 20;
  for (int j = 0; j < cells; ++j) grid.y.push_back(-0.5 * kWidth + (j + 0.5) * kWidth / cells);
  std::vector<double> start(cells);
  for (int j = 0; j < cells; ++j) start[static_cast<std::size_t>(j)] = 0.5 + 0.1 * std::sin(1.7 * j);
  dc::IntegratorOptions opt;
  opt.dt_max = 0.5 / 20.0;
  const auto profile = dc::StressProfile::exponential(kA, kB, kRho);
  const dc::ConcentrationMap data = dc::model_map(grid, profile, kWidth, start, 0.5, 4.5e-3, 1e-5, opt);
  for (int j = 0; j < cells; ++j)
    EXPECT_EQ(data.phi[0][static_cast<std::size_t>(j)], start[static_cast<std::size_t>(j)]);
  dc::FitSetup setup;
  setup.profile = profile;
  setup.q0 = 3e-3;
  setup.d0 = 2e-5;
  setup.from_first_frame = true;
  const dc::FitResult r = dc::fit_map(data, setup);
  EXPECT_NEAR(r.values[0], 4.5e-3, 1e-9);
  EXPECT_NEAR(r.values[1], 1e-5, 1e-11);
  EXPECT_EQ(r.fitted_frames, 9);
  EXPECT_EQ(r.points, 9 * cells);
  EXPECT_TRUE(std::isnan(r.residual.phi[0][3]));
  // From a uniform start the same map cannot be matched.
  setup.from_first_frame = false;
  EXPECT_GT(dc::fit_map(data, setup).residual_std, 1e-3);
}

// A map without segregation (φ = 0.5 plus noise): the best fit has q ≈ 0, where the map stays
// uniform whatever D is, so D is not determined. Not a result: converged = false with a reason,
// NaN values and errors.
TEST(ContinuumFit, MapWithoutSegregationIsNotAResult) {
  const dc::ConcentrationMap data = synthetic(0.0, 1e-5, 0.02, 3, 20, 10, 6.0);
  dc::FitSetup setup;
  setup.profile = dc::StressProfile::exponential(kA, kB, kRho);
  setup.q0 = 3e-3;
  setup.d0 = 2e-5;
  setup.phi0 = 0.5;
  const dc::FitResult r = dc::fit_map(data, setup);
  std::printf("no segregation: raw q = %.4g s, D = %.4g m^2/s; converged %d: %s\n", r.raw_values[0], r.raw_values[1],
              r.converged, r.reason.c_str());
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.reason, "");
  EXPECT_TRUE(std::isnan(r.values[0]) && std::isnan(r.values[1]));
  EXPECT_TRUE(std::isnan(r.std_errors[0]) && std::isnan(r.std_errors[1]));
}
