// The moving-block bootstrap of the continuum fit (bootstrap.hpp): on synthetic [7.1]–[7.3] maps
// whose noise is AR(1)-correlated in time, as the residuals of a DEM map are, the standard errors
// s² (JᵀJ)⁻¹ (which assume independent residuals) cover the truth far less often than the nominal
// 68 % of a 1σ interval, and the bootstrap errors come close to it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>

#include "demix/continuum/bootstrap.hpp"
#include "demix/continuum/fit.hpp"
#include "synthetic_map.hpp"

namespace dc = demix::continuum;

namespace {

using continuum_test::kA;
using continuum_test::kB;
using continuum_test::kRho;
using continuum_test::Normal;

dc::IntegratorOptions coarse(double t_end, int frames) {
  dc::IntegratorOptions opt;
  opt.dt_max = t_end / (frames - 1) / 2.0;  // the data and the fit use the same discrete model
  return opt;
}

/// The solver's map of [7.1] (uniform φ0 = 0.5 [7.2]) plus noise that is AR(1) in time in each
/// cell: e_k = r e_{k−1} + sqrt(1 − r²) σ ξ_k (stationary, standard deviation σ, lag-1
/// autocorrelation r), independent between cells.
dc::ConcentrationMap ar1_map(double q, double d, double sigma, double r, std::uint64_t seed, int cells, int frames,
                             double t_end) {
  dc::ConcentrationMap m = continuum_test::model_of(q, d, cells, frames, t_end, coarse(t_end, frames));
  Normal normal(seed);
  for (int j = 0; j < cells; ++j) {
    double e = sigma * normal();
    for (int k = 0; k < frames; ++k) {
      if (k > 0) e = r * e + std::sqrt(1.0 - r * r) * sigma * normal();
      m.phi[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] += e;
    }
  }
  return m;
}

}  // namespace

TEST(ContinuumBootstrap, BlockLengthFormula) {
  // L = ceil((6 r² / (1 − r²)²)^{1/3} n^{1/3}), 1 ≤ L ≤ n/2; 1 for uncorrelated residuals.
  EXPECT_EQ(dc::automatic_block_length(0.0, 40), 1);
  EXPECT_EQ(dc::automatic_block_length(-0.3, 40), 1);
  EXPECT_EQ(dc::automatic_block_length(0.9, 40), static_cast<int>(std::ceil(std::cbrt(6 * 0.81 / (0.19 * 0.19) * 40))));
  EXPECT_EQ(dc::automatic_block_length(0.99, 20), 10);  // capped at n/2
  // The lag-1 autocorrelation of a long AR(1) series is its r.
  Normal normal(7);
  std::vector<std::vector<double>> rows(20000, std::vector<double>(1));
  double e = 0;
  for (auto& row : rows) row[0] = e = 0.8 * e + normal();
  EXPECT_NEAR(dc::lag1_autocorrelation(rows), 0.8, 0.02);
}

TEST(ContinuumBootstrap, SameSeedSameReplicatesAndBlocksKeepRows) {
  // Rows are resampled whole, in blocks of L consecutive (circular) rows: with L = n the replicate
  // is a rotation of the residual rows, so every replicate holds each residual row exactly once.
  const int n = 6;
  std::vector<std::vector<double>> model(n, std::vector<double>(3, 0.0)), res = model;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < 3; ++j) res[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] = 10.0 * k + j;
  int calls = 0;
  auto check = [&](const std::vector<std::vector<double>>& rows) {
    ++calls;
    const double shift = rows[0][0] / 10.0;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < 3; ++j)
        EXPECT_EQ(rows[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)], 10.0 * std::fmod(shift + k, n) + j);
    return std::vector<double>{rows[0][0]};
  };
  const dc::BootstrapResult a = dc::block_bootstrap(model, res, {30, n, 5}, check);
  EXPECT_EQ(calls, 30);
  EXPECT_EQ(a.replicates, 30);
  EXPECT_GT(a.std_errors[0], 0.0);  // the rotations differ
  const dc::BootstrapResult b = dc::block_bootstrap(model, res, {30, n, 5}, check);
  EXPECT_EQ(a.std_errors[0], b.std_errors[0]);
  const dc::BootstrapResult c = dc::block_bootstrap(model, res, {30, n, 6}, check);
  EXPECT_NE(a.std_errors[0], c.std_errors[0]);
}

TEST(ContinuumBootstrap, CoverageWithAr1CorrelatedNoise) {
  // Truth as in test_fit: q = 4.5e-3 s, D = 1e-5 m²/s on W = 60 mm (σ^k = 5 e^{60|y|} Pa,
  // ρ = 1500 kg/m³), 10 cells, 48 frames over 8 s (the transient, ≈ 3 s, and the steady state),
  // noise σ = 0.02 with lag-1 autocorrelation 0.9 in time (a correlation time of ≈ 10 frames).
  const double q_true = 4.5e-3, d_true = 1e-5, sigma = 0.02, r = 0.9, t_end = 8.0;
  const int cells = 10, frames = 48, seeds = 40, replicates = 40;
  int naive_q = 0, naive_d = 0, block_q = 0, block_d = 0, cell_q = 0, cell_d = 0;
  double lag_sum = 0, block_ratio = 0, cell_ratio = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const dc::ConcentrationMap data =
        ar1_map(q_true, d_true, sigma, r, static_cast<std::uint64_t>(seed), cells, frames, t_end);
    for (const dc::BootstrapScheme scheme : {dc::BootstrapScheme::blocks, dc::BootstrapScheme::cells}) {
      dc::FitSetup setup;
      setup.profile = dc::StressProfile::exponential(kA, kB, kRho);
      setup.phi0 = 0.5;
      setup.q0 = q_true;
      setup.d0 = d_true;
      setup.integrator = coarse(t_end, frames);
      setup.bootstrap = {replicates, 0, static_cast<std::uint64_t>(1000 + seed), scheme};
      const dc::FitResult f = dc::fit_map(data, setup);
      ASSERT_TRUE(f.converged);
      ASSERT_EQ(f.bootstrap.replicates + f.bootstrap.failed, replicates);
      ASSERT_GE(f.bootstrap.replicates, replicates - 2);
      const double eq = std::abs(f.values[0] - q_true), ed = std::abs(f.values[1] - d_true);
      const int in_q = eq < f.bootstrap.std_errors[0] ? 1 : 0;
      const int in_d = ed < f.bootstrap.std_errors[1] ? 1 : 0;
      const double ratio = f.bootstrap.std_errors[0] / f.std_errors[0];
      if (scheme == dc::BootstrapScheme::blocks) {
        naive_q += eq < f.std_errors[0] ? 1 : 0;
        naive_d += ed < f.std_errors[1] ? 1 : 0;
        lag_sum += f.bootstrap.lag1;
        block_q += in_q;
        block_d += in_d;
        block_ratio += ratio;
      } else {
        cell_q += in_q;
        cell_d += in_d;
        cell_ratio += ratio;
      }
    }
  }
  const double n = seeds;
  std::printf(
      "1-sigma coverage over %d seeds: naive q %.3f D %.3f; blocks q %.3f D %.3f; cells q %.3f "
      "D %.3f; mean lag-1 %.3f; mean bootstrap/naive error of q: blocks %.2f, cells %.2f\n",
      seeds, naive_q / n, naive_d / n, block_q / n, block_d / n, cell_q / n, cell_d / n, lag_sum / n, block_ratio / n,
      cell_ratio / n);
  // The residuals carry the noise's correlation (the estimate is biased low on 48 frames).
  EXPECT_GT(lag_sum / n, 0.7);
  // Bounds (40 seeds: a binomial count at p = 0.68 has a standard deviation of 0.074). The naive
  // errors are too small by a factor ≈ 4–5 (coverage ≈ P(|z| < 0.22) ≈ 0.17): below 0.3 fails only
  // if they were within ≈ 2.5x of right.
  EXPECT_LT(naive_q / n, 0.3);
  EXPECT_LT(naive_d / n, 0.3);
  // Moving blocks: better than naive, but blocks of L ≈ 16 of 48 frames cut the correlation
  // (variance low by ≈ τ/L, τ ≈ 10 frames) and the fitted residuals lack the part the fit absorbed:
  // measured ≈ 0.35. Asserted: errors at least 1.5x the naive ones and coverage above naive + 0.1.
  EXPECT_GT(block_ratio / n, 1.5);
  EXPECT_GT(block_q / n, naive_q / n + 0.1);
  EXPECT_GT(block_d / n, naive_d / n + 0.1);
  // Cells (each cell's whole series, random sign): keeps the time correlation; near 0.68, a little
  // below (10 cells, 2 parameters: the fit absorbs ≈ p/G of the cell-level variance). Bounds
  // 0.5 … 0.85 (≈ −2.4σ … +2.3σ of the binomial at 0.68) fail for errors off by ≈ 1.4x.
  EXPECT_GT(cell_q / n, 0.5);
  EXPECT_GT(cell_d / n, 0.5);
  EXPECT_LT(cell_q / n, 0.85);
  EXPECT_LT(cell_d / n, 0.85);
}
