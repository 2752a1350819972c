#pragma once
// Nonlinear least squares for the analysis fits (segregation index σ̄(t), shear band [2.1]):
// minimise Σ_k (y(t_k; p) − y_k)² by Levenberg–Marquardt (Eigen's unsupported module, analytic
// Jacobian supplied by the model), from a start the caller chose (each fit grids its nonlinear
// parameters first). Standard errors from the covariance cov = s² (JᵀJ)⁻¹, s² = RSS/(n − p).
#include <functional>
#include <string>
#include <vector>

namespace demix::analysis {

/// A model y(t; p); when grad is not null it receives ∂y/∂p_a for a = 0 … p.size() − 1.
using CurveModel = std::function<double(double t, const std::vector<double>& p, double* grad)>;

struct CurveFit {
  std::vector<std::string> names;
  std::vector<double> values, errors;           ///< errors: sqrt(diag cov); NaN if JᵀJ is singular
  std::vector<std::vector<double>> covariance;  ///< s² (JᵀJ)⁻¹
  double rss = 0.0;                             ///< residual sum of squares
  double residual_std = 0.0;                    ///< s = sqrt(RSS/(n − p))
  int points = 0, dof = 0;
  bool converged = false;      ///< the Levenberg–Marquardt iteration stopped on a tolerance
  bool covariance_ok = false;  ///< JᵀJ invertible and n > p
};

/// Fits `model` to (t, y) from `start`. Throws InputError if t and y differ in length or there are
/// no more points than parameters. If the iteration ends worse than the start (or non-finite),
/// the start is kept.
CurveFit fit_curve(const std::vector<double>& t, const std::vector<double>& y, const CurveModel& model,
                   const std::vector<double>& start, const std::vector<std::string>& names);

}  // namespace demix::analysis
