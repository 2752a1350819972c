// The 1-D kinetic-stress model [7.1]-[7.3]: conservation, the closed-form steady state, the
// analytic diffusion solution, and time convergence of BDF2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "demix/continuum/model1d.hpp"

namespace dc = demix::continuum;

namespace {

// A chute-like profile: W = 6 cm, σ^k_yy = A exp(B|y|) rising ×6 from the centre to the walls.
constexpr double kWidth = 0.06, kRho = 1500.0, kA = 5.0, kB = 60.0;

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

/// Closed-form steady state of [7.1] with [7.3] and constant ρ. Zero flux everywhere gives
/// D φ' = q φ(1−φ) (1/ρ) σ', i.e. d/dy ln(φ/(1−φ)) = (q/(Dρ)) dσ/dy, so
///   φ(y) = 1 / (1 + exp(−κ σ(y)/A − C)),  κ = q A/(D ρ),  σ(y)/A = exp(B|y|),
/// with C fixed by mass: ∫ φ dy = φ0 W. The integral (symmetric in y) is done by Simpson's rule
/// on 20 000 intervals of [0, W/2] (error ~1e-17) and C by bisection.
struct ClosedFormSteady {
  double kappa, c = 0;
  ClosedFormSteady(double q, double d, double phi0) : kappa(q * kA / (d * kRho)) {
    auto mean_of = [&](double cc) {
      const int n = 20000;
      const double half = 0.5 * kWidth, h = half / n;
      double s = 0;
      for (int i = 0; i <= n; ++i) {
        const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
        s += w * (*this)(i * h, cc);
      }
      return 2.0 * s * h / 3.0 / kWidth;
    };
    double lo = -100, hi = 100;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (mean_of(mid) < phi0 ? lo : hi) = mid;
    }
    c = 0.5 * (lo + hi);
  }
  double operator()(double y, double cc) const { return dc::logistic(kappa * std::exp(kB * std::abs(y)) + cc); }
  double operator()(double y) const { return (*this)(y, c); }
};

dc::Model1D make_model(int cells, double q, double d) {
  dc::Model1DParams p;
  p.width = kWidth;
  p.cells = cells;
  p.q = q;
  p.diffusivity = d;
  return dc::Model1D(p, dc::StressProfile::exponential(kA, kB, kRho));
}

}  // namespace

TEST(Continuum1D, SegregationIndexMatchesDefinition) {
  // SPEC §3.3: sqrt(Σ (φ_j − ⟨φ⟩)² / (N_y − 1)); for {0, 1}: sqrt(0.5), for {0.2, 0.4, 0.6}: 0.2.
  EXPECT_DOUBLE_EQ(dc::segregation_index({0.0, 1.0}), std::sqrt(0.5));
  EXPECT_NEAR(dc::segregation_index({0.2, 0.4, 0.6}), 0.2, 1e-15);
  EXPECT_EQ(dc::segregation_index({0.5, 0.5, 0.5, 0.5}), 0.0);
}

TEST(Continuum1D, MassConservedToRoundOffWithStrongSegregation) {
  // Test 1: strong segregation (logit φ spans κ (e^{BW/2} − 1) ≈ 40 across the half width) over
  // a long run to steady state: ∫φ dy is constant to 1e-12 relative, φ stays in [0, 1].
  const double d = 1e-5, q = 4.0 * d * kRho / kA * 2.0;  // κ = 8
  const dc::Model1D m = make_model(100, q, d);
  const std::vector<double> phi0(100, 0.5);
  const double m0 = dc::total_mass(m.system(), phi0);
  std::vector<double> times;
  const double t_diff = kWidth * kWidth / d;  // 360 s
  for (int k = 1; k <= 100; ++k) times.push_back(0.05 * t_diff * k);
  dc::IntegratorOptions opt;
  opt.dt_max = 0.2;
  const dc::Solution1D s = dc::solve(m, phi0, times, opt);
  double worst = 0, lo = 1, hi = 0;
  for (const auto& phi : s.phi) {
    worst = std::max(worst, std::abs(dc::total_mass(m.system(), phi) - m0) / m0);
    for (const double v : phi) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  // Strong segregation really happened: the centre is nearly free of large particles, the walls
  // nearly pure, and the run reached the directly computed steady state.
  EXPECT_LT(s.phi.back()[50], 1e-3);
  EXPECT_GT(s.phi.back()[0], 0.999);
  const std::vector<double> steady = m.steady_state(m0);
  EXPECT_LT(max_abs_diff(s.phi.back(), steady), 1e-9);
  EXPECT_GT(dc::segregation_index(s.phi.back()), 0.4);
  std::printf("mass: worst relative drift %.3e, phi in [%.3e, %.17g]\n", worst, lo, hi);
}

TEST(Continuum1D, SteadyStateConvergesToClosedFormAtSecondOrder) {
  // Test 2: discrete steady state (direct solve) vs the closed form of [7.1] with [7.3].
  const double d = 1e-5, q = 1.5 * d * kRho / kA;  // κ = 1.5: φ from ≈0.09 to ≈0.93
  const ClosedFormSteady exact(q, d, 0.5);
  std::vector<double> err;
  for (const int n : {40, 80, 160, 320, 640}) {
    const dc::Model1D m = make_model(n, q, d);
    const std::vector<double> phi = m.steady_state(0.5 * kWidth);
    double e = 0;
    for (int j = 0; j < n; ++j) e = std::max(e, std::abs(phi[j] - exact(m.centres()[j])));
    err.push_back(e);
  }
  for (std::size_t i = 1; i < err.size(); ++i) {
    const double order = std::log2(err[i - 1] / err[i]);
    EXPECT_GT(order, 1.9) << "refinement " << i << ": errors " << err[i - 1] << " -> " << err[i];
    EXPECT_LT(order, 2.1);
    std::printf("steady N=%d: max error %.3e, order %.3f\n", 40 << i, err[i], order);
  }
  EXPECT_LT(err.back(), 1e-4);
  // The closed form really is segregated: large species concentrated at the walls.
  EXPECT_LT(exact(0.0), 0.2);
  EXPECT_GT(exact(0.5 * kWidth), 0.8);
}

TEST(Continuum1D, TimeSolutionApproachesDirectSteadyState) {
  const double d = 1e-5, q = 1.5 * d * kRho / kA;
  const dc::Model1D m = make_model(60, q, d);
  const std::vector<double> phi0(60, 0.5);
  dc::IntegratorOptions opt;
  opt.dt_max = 1.0;
  const dc::Solution1D s = dc::solve(m, phi0, {3600.0}, opt);
  const std::vector<double> steady = m.steady_state(0.5 * kWidth);
  EXPECT_LT(max_abs_diff(s.phi.back(), steady), 1e-10);
}

TEST(Continuum1D, PureDiffusionMatchesCosineModesAtSecondOrder) {
  // Test 3: q = 0, φ0 = 0.5 + 0.2 cos(π ξ) + 0.1 cos(3π ξ) with ξ = (y + W/2)/W; [7.1] with [7.3]
  // gives φ = 0.5 + Σ a_k cos(kπξ) exp(−D (kπ/W)² t). Space and time refined together (dt ∝ h).
  const double d = 1e-5, t_end = 0.05 * kWidth * kWidth / d;
  std::vector<double> err;
  for (const int n : {16, 32, 64, 128, 256}) {
    const dc::Model1D m = make_model(n, 0.0, d);
    auto exact = [&](double y, double t) {
      const double xi = (y + 0.5 * kWidth) / kWidth, k1 = std::numbers::pi / kWidth;
      return 0.5 + 0.2 * std::cos(std::numbers::pi * xi) * std::exp(-d * k1 * k1 * t) +
             0.1 * std::cos(3 * std::numbers::pi * xi) * std::exp(-9 * d * k1 * k1 * t);
    };
    std::vector<double> phi0(n);
    for (int j = 0; j < n; ++j) phi0[j] = exact(m.centres()[j], 0.0);
    dc::IntegratorOptions opt;
    opt.dt_max = t_end / (2.0 * n);
    const dc::Solution1D s = dc::solve(m, phi0, {t_end}, opt);
    double e = 0;
    for (int j = 0; j < n; ++j) e = std::max(e, std::abs(s.phi[0][j] - exact(m.centres()[j], t_end)));
    err.push_back(e);
  }
  for (std::size_t i = 1; i < err.size(); ++i) {
    const double order = std::log2(err[i - 1] / err[i]);
    EXPECT_GT(order, 1.9) << "refinement " << i << ": errors " << err[i - 1] << " -> " << err[i];
    EXPECT_LT(order, 2.2);
    std::printf("diffusion N=%d: max error %.3e, order %.3f\n", 16 << i, err[i], order);
  }
  EXPECT_LT(err.back(), 1e-4);
}

TEST(Continuum1D, Bdf2IsSecondOrderInTime) {
  // Fixed grid, segregating run: the error against a 64× finer step falls 4× per halving.
  const double d = 1e-5, q = 3.0 * d * kRho / kA;
  const dc::Model1D m = make_model(64, q, d);
  const std::vector<double> phi0(64, 0.5);
  const double t_end = 2.0;
  auto run = [&](double dt) {
    dc::IntegratorOptions opt;
    opt.dt_max = dt;
    return dc::solve(m, phi0, {t_end}, opt).phi[0];
  };
  const std::vector<double> ref = run(t_end / 2560);
  std::vector<double> err;
  for (const int steps : {10, 20, 40, 80}) err.push_back(max_abs_diff(run(t_end / steps), ref));
  for (std::size_t i = 1; i < err.size(); ++i) {
    const double order = std::log2(err[i - 1] / err[i]);
    EXPECT_GT(order, 1.8) << "refinement " << i << ": errors " << err[i - 1] << " -> " << err[i];
    EXPECT_LT(order, 2.3);
    std::printf("BDF2 dt=T/%d: max error %.3e, order %.3f\n", 10 << i, err[i], order);
  }
}

TEST(Continuum1D, BackwardEulerIsFirstOrderAndBounded) {
  const double d = 1e-5, q = 3.0 * d * kRho / kA;
  const dc::Model1D m = make_model(64, q, d);
  const std::vector<double> phi0(64, 0.5);
  const double t_end = 2.0;
  auto run = [&](double dt) {
    dc::IntegratorOptions opt;
    opt.dt_max = dt;
    opt.scheme = dc::TimeScheme::backward_euler;
    return dc::solve(m, phi0, {t_end}, opt).phi[0];
  };
  const std::vector<double> ref = run(t_end / 5120);
  const double e1 = max_abs_diff(run(t_end / 20), ref), e2 = max_abs_diff(run(t_end / 40), ref);
  EXPECT_NEAR(std::log2(e1 / e2), 1.0, 0.15);
}

TEST(Continuum1D, LargeSpeciesMovesUpTheKineticStressGradient) {
  // Sign of [7.1]: q > 0 carries the large species toward the walls (σ^k larger there, B > 0);
  // q < 0 toward the centre.
  const double d = 1e-5;
  for (const double sign : {1.0, -1.0}) {
    const dc::Model1D m = make_model(40, sign * 2.0 * d * kRho / kA, d);
    const std::vector<double> phi = m.steady_state(0.5 * kWidth);
    EXPECT_EQ(phi.front() > phi[20], sign > 0);
    EXPECT_NEAR(phi.front(), phi.back(), 1e-12);  // symmetric profile
  }
}
