// The least-squares solver and the verdict shared by every fit (src/demix/fit): the covariance of a
// straight-line fit against its closed form, its independence of the parameters' units, the
// naming of a parameter the residuals do not depend on and of a degenerate pair, the solver on an
// exponential with a known optimum, and each check of the verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "demix/fit/least_squares.hpp"
#include "demix/fit/verdict.hpp"

namespace fit = demix::fit;

namespace {

/// The Jacobian of y = a + b x at the points x: columns 1 and x (times `scale_b`).
Eigen::MatrixXd line_jacobian(const std::vector<double>& x, double scale_b) {
  Eigen::MatrixXd j(static_cast<Eigen::Index>(x.size()), 2);
  for (std::size_t k = 0; k < x.size(); ++k) {
    j(static_cast<Eigen::Index>(k), 0) = 1.0;
    j(static_cast<Eigen::Index>(k), 1) = scale_b * x[k];
  }
  return j;
}

}  // namespace

// y = a + b x, n points: (JᵀJ)⁻¹ = [[Σx², −Σx], [−Σx, n]] / (n Σx² − (Σx)²), times s² = RSS/(n − 2).
TEST(FitCovariance, StraightLineMatchesTheClosedForm) {
  const std::vector<double> x{0.0, 1.0, 2.0, 4.0, 7.0};
  const double n = 5, sx = 14, sxx = 70, det = n * sxx - sx * sx, rss = 0.3, s2 = rss / 3.0;
  const fit::Covariance c = fit::covariance(line_jacobian(x, 1.0), rss, 3, {"a", "b"});
  ASSERT_TRUE(c.defined) << c.problem;
  EXPECT_NEAR(c.matrix[0][0], s2 * sxx / det, 1e-14);
  EXPECT_NEAR(c.matrix[0][1], -s2 * sx / det, 1e-14);
  EXPECT_NEAR(c.matrix[1][1], s2 * n / det, 1e-14);
  EXPECT_NEAR(c.errors[1], std::sqrt(s2 * n / det), 1e-14);
  // The condition number is that of the correlation form: unchanged when b is measured in units
  // 1e10 times smaller (its column 1e10 times larger), and its error scales by 1e-10.
  const fit::Covariance scaled = fit::covariance(line_jacobian(x, 1e10), rss, 3, {"a", "b"});
  ASSERT_TRUE(scaled.defined);
  EXPECT_NEAR(scaled.condition / c.condition, 1.0, 1e-10);
  EXPECT_NEAR(scaled.errors[1] * 1e10 / c.errors[1], 1.0, 1e-10);
  EXPECT_NEAR(scaled.errors[0] / c.errors[0], 1.0, 1e-10);
  // No degrees of freedom: undefined.
  EXPECT_FALSE(fit::covariance(line_jacobian({0.0, 1.0}, 1.0), 0.0, 0, {"a", "b"}).defined);
}

TEST(FitCovariance, NamesTheParametersThatAreNotDetermined) {
  const std::vector<double> x{0.0, 1.0, 2.0, 3.0};
  Eigen::MatrixXd j = line_jacobian(x, 1.0);
  Eigen::MatrixXd flat(4, 3);
  flat << j, Eigen::VectorXd::Zero(4);
  const fit::Covariance c = fit::covariance(flat, 1.0, 1, {"a", "b", "c"});
  EXPECT_FALSE(c.defined);
  EXPECT_EQ(c.problem, "singular Jacobian: the residuals do not depend on c");
  Eigen::MatrixXd twin(4, 3);
  twin << j, 2.0 * j.col(1);  // c acts exactly as 2 b
  const fit::Covariance d = fit::covariance(twin, 1.0, 1, {"a", "b", "c"});
  EXPECT_FALSE(d.defined);
  EXPECT_NE(d.problem.find("b, c not separately determined"), std::string::npos) << d.problem;
}

// y = 2 exp(−t/3) sampled without noise: the solver (central differences, no analytic Jacobian)
// reaches the optimum from a start a factor 2 away in both, and says it converged.
TEST(FitSolver, ReachesAKnownOptimum) {
  std::vector<double> t, y;
  for (int k = 0; k < 30; ++k) {
    t.push_back(0.5 * k);
    y.push_back(2.0 * std::exp(-t.back() / 3.0));
  }
  fit::Problem p;
  p.parameters = 2;
  p.residuals = 30;
  p.residual = [&](const Eigen::VectorXd& v, Eigen::VectorXd& r) {
    for (std::size_t k = 0; k < t.size(); ++k) r[static_cast<Eigen::Index>(k)] = v[0] * std::exp(-t[k] / v[1]) - y[k];
    return true;
  };
  Eigen::VectorXd start(2);
  start << 1.0, 6.0;
  const fit::Solution s = fit::minimize(p, start);
  EXPECT_TRUE(s.converged) << s.status_text;
  EXPECT_NEAR(s.x[0], 2.0, 1e-8);
  EXPECT_NEAR(s.x[1], 3.0, 1e-8);
  EXPECT_GT(s.evaluations, 0);
  // A model that cannot be evaluated stops the solver: not converged.
  p.residual = [](const Eigen::VectorXd&, Eigen::VectorXd&) { return false; };
  const fit::Solution f = fit::minimize(p, start);
  EXPECT_FALSE(f.converged);
  EXPECT_EQ(f.status_text, "the model could not be evaluated");
}

TEST(FitVerdict, EachCheckFailsWithItsReason) {
  fit::Verdict v;
  EXPECT_TRUE(v.converged());
  EXPECT_EQ(v.reason(), "");
  fit::check_optimizer(v, true, "relative error too small");
  fit::check_covariance(v, true, 10.0, "");
  fit::check_errors(v, {"a", "b"}, {0.1, 0.2});
  fit::check_range(v, "R_c", 0.1, 0.06, 0.14, "the fitted r-range");
  fit::check_positive(v, "W", 0.01, "a width");
  fit::check_bounds(v, "D", 1e-6, 1e-12, 1.0, "the resolvable range");
  fit::check_determined(v, "tau", 3.0, 0.5);
  EXPECT_TRUE(v.converged()) << v.reason();
  fit::check_optimizer(v, false, "evaluation limit reached");
  fit::check_covariance(v, true, 1e13, "");
  fit::check_errors(v, {"a", "b"}, {0.1, std::nan("")});
  fit::check_range(v, "R_c", -0.31, 0.06, 0.14, "the fitted r-range");
  fit::check_positive(v, "W", -0.01, "a width");
  fit::check_bounds(v, "D", 2.7e-25, 1e-12, 1.0, "the resolvable range");
  fit::check_determined(v, "tau", 3.0, 5.0);
  ASSERT_EQ(v.reasons.size(), 7U);
  EXPECT_EQ(v.reasons[0], "the optimiser did not converge (evaluation limit reached)");
  EXPECT_NE(v.reasons[1].find("ill-conditioned Jacobian"), std::string::npos);
  EXPECT_EQ(v.reasons[2], "undefined standard error of b");
  EXPECT_EQ(v.reasons[3], "R_c = -0.31 outside the fitted r-range [0.06, 0.14]");
  EXPECT_EQ(v.reasons[4], "W = -0.01 <= 0 (a width)");
  EXPECT_EQ(v.reasons[5], "D = 2.7e-25 at its lower bound 1e-12 (the resolvable range)");
  EXPECT_EQ(v.reasons[6], "tau undetermined (standard error 5 > 3)");
  EXPECT_EQ(v.reason().find(v.reasons[0] + "; " + v.reasons[1]), 0U);
  std::vector<double> values{1.0, 2.0};
  fit::withhold(v, values);
  EXPECT_TRUE(std::isnan(values[0]) && std::isnan(values[1]));
  EXPECT_TRUE(std::isnan(fit::reported(v, 1.0)));
  EXPECT_EQ(fit::reported(fit::Verdict{}, 1.0), 1.0);
  fit::Verdict nan_bound;
  fit::check_bounds(nan_bound, "D", std::nan(""), 0.0, 1.0, "x");
  fit::check_range(nan_bound, "R_c", std::nan(""), 0.0, 1.0, "x");
  EXPECT_EQ(nan_bound.reasons.size(), 2U);  // NaN never passes
}
