#pragma once
// The one nonlinear least-squares solver of the project: minimise Σ_k r_k(x)² by Levenberg–
// Marquardt (Eigen's port of MINPACK's lmder) from a start the caller chose, with an analytic
// Jacobian or central differences, and the covariance of the optimum
//   cov = s² (JᵀJ)⁻¹,  s² = RSS/(n − p),
// computed from the SVD of the column-scaled Jacobian J S (S = diag(1/|J_·a|)), whose condition
// number squared is that of the correlation form S JᵀJ S: scale-free, so parameters of very
// different units (q in s, D in m²/s) do not make a well-determined fit look singular.
// Used by the analysis curve fits (curve_fit.hpp), the continuum map fits (fit_common.hpp) and the
// imaging purging fit (purging_fit.hpp); fit/verdict.hpp turns its outcome into a verdict.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Dense>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "demix/fit/verdict.hpp"

namespace demix::fit {

struct Problem {
  int parameters = 0, residuals = 0;
  /// r(x) into r (size `residuals`); false where the model cannot be evaluated (the solver stops).
  std::function<bool(const Eigen::VectorXd& x, Eigen::VectorXd& r)> residual;
  /// ∂r/∂x into j (residuals × parameters); when empty, central differences with the step
  /// 1e-6 max(1, |x_a|).
  std::function<bool(const Eigen::VectorXd& x, Eigen::MatrixXd& j)> jacobian;
};

struct Tolerances {
  double xtol = 1e-12;  ///< relative change of x
  double ftol = 1e-14;  ///< relative reduction of the sum of squares
  int max_evaluations = 4000;
};

struct Solution {
  Eigen::VectorXd x;        ///< the end point (the start if the solver could not begin)
  int status = 0;           ///< Eigen::LevenbergMarquardtSpace::Status
  bool converged = false;   ///< stopped on a tolerance (statuses 1–4, 6–8), not on the limit or a failure
  std::string status_text;  ///< the status in words
  int evaluations = 0;      ///< residual evaluations (Jacobian ones not counted)
};

/// Levenberg–Marquardt from `start`. Throws std::invalid_argument if the problem has fewer
/// residuals than parameters or no residual function.
Solution minimize(const Problem& p, const Eigen::VectorXd& start, const Tolerances& tol = {});

/// The status of a Levenberg–Marquardt run in words ("relative reduction too small", …).
std::string status_text(int status);

struct Covariance {
  std::vector<std::vector<double>> matrix;  ///< s² (JᵀJ)⁻¹; NaN when undefined
  std::vector<double> errors;               ///< sqrt of its diagonal; NaN when undefined
  bool defined = false;                     ///< JᵀJ invertible (scaled condition ≤ 1e15), n > p, all finite
  double condition = std::numeric_limits<double>::infinity();  ///< of S JᵀJ S (∞ if singular)
  std::string problem;                                         ///< why undefined, naming the parameters ("" if defined)
};

/// The covariance s² (JᵀJ)⁻¹ with s² = rss/dof, for parameters `names` (the columns of jac).
Covariance covariance(const Eigen::MatrixXd& jac, double rss, int dof, const std::vector<std::string>& names);

/// The generic checks of a fit: the optimiser's stop, the covariance and its conditioning, and the
/// finiteness of every error (verdict.hpp). The fit adds its parameter ranges.
Verdict generic_verdict(bool optimizer_converged, const std::string& status, const Covariance& c,
                        const std::vector<std::string>& names);

}  // namespace demix::fit
