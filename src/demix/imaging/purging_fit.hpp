#pragma once
// The purging law of the shear band [SPEC §5]:
//   Δr(t)/R_o = A_0 (1 − exp(−(t − t_d)/t_0))  for t > t_d,  0 before,
// fitted by nonlinear least squares (Eigen's Levenberg–Marquardt, analytic Jacobian).
#include <vector>

namespace demix::imaging {

struct PurgingFit {
  double A0 = 0.0, t0 = 0.0, td = 0.0;              ///< A0 dimensionless, times in s
  double A0_err = 0.0, t0_err = 0.0, td_err = 0.0;  ///< standard errors, sqrt(diag(s² (JᵀJ)⁻¹))
  double rms = 0.0;                                 ///< RMS residual (units of y)
  int points = 0;
  bool covariance_ok = false;  ///< false if JᵀJ was singular (errors are then NaN)
};

/// The model value at t.
double purging_law(double t, double A0, double t0, double td);

/// Fits the law to y(t) (y = Δr/R_o). Starts from the best point of a grid over (t_d, t_0) with
/// A_0 solved linearly, then refines all three by Levenberg–Marquardt; standard errors from the
/// covariance s² (JᵀJ)⁻¹ with s² = RSS / (n − 3). Throws InputError with fewer than 4 points, or
/// when y is never positive (no purged zone to fit).
PurgingFit fit_purging(const std::vector<double>& t, const std::vector<double>& y);

}  // namespace demix::imaging
