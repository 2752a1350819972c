#pragma once
// Test support shared by the continuum fit tests (test_fit, test_bootstrap, test_fit2d): the
// deterministic noise and the grid of the synthetic [7.1]–[7.3] maps made by the solver.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "demix/continuum/fit.hpp"

namespace continuum_test {

namespace dc = demix::continuum;

/// The chute-like synthetic case: W = 0.06 m, ρ = 1500 kg/m³, σ^k_yy = A e^{B|y|}.
inline constexpr double kWidth = 0.06, kRho = 1500.0, kA = 5.0, kB = 60.0;

/// Deterministic standard normal deviates (Box–Muller on a 64-bit Mersenne twister).
struct Normal {
  std::mt19937_64 rng;
  explicit Normal(std::uint64_t seed) : rng(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
};

/// The solver's map of [7.1] on `cells` cells of the width kWidth at `frames` equally spaced times
/// from 0 to t_end, from the uniform φ0 = 0.5 [7.2], without noise.
inline dc::ConcentrationMap model_of(double q, double d, int cells, int frames, double t_end,
                                     const dc::IntegratorOptions& opt) {
  dc::ConcentrationMap grid;
  for (int k = 0; k < frames; ++k) grid.times.push_back(t_end * k / (frames - 1));
  const double h = kWidth / cells;
  for (int j = 0; j < cells; ++j) grid.y.push_back(-0.5 * kWidth + (j + 0.5) * h);
  return dc::model_map(grid, dc::StressProfile::exponential(kA, kB, kRho), kWidth, 0.5, q, d, opt);
}

}  // namespace continuum_test
