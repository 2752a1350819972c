#pragma once
// The purging law of the shear band [SPEC §5]:
//   Δr(t)/R_o = A_0 (1 − exp(−(t − t_d)/t_0))  for t > t_d,  0 before,
// fitted by nonlinear least squares (the project's Levenberg–Marquardt, fit/least_squares.hpp,
// analytic Jacobian), with the verdict of fit/verdict.hpp.
#include <string>
#include <vector>

namespace demix::imaging {

struct PurgingFit {
  /// Reported law, A0 dimensionless, times in s, with standard errors sqrt(diag(s² (JᵀJ)⁻¹)):
  /// NaN unless the fit is a result.
  double A0 = 0.0, t0 = 0.0, td = 0.0;
  double A0_err = 0.0, t0_err = 0.0, td_err = 0.0;
  /// The optimiser's own A0, t0, td and their errors (NaN where undefined), kept for a non-result.
  std::vector<double> raw_values, raw_errors;
  double rms = 0.0;        ///< RMS residual at the raw optimum (units of y)
  double condition = 0.0;  ///< condition number of the scaled JᵀJ (∞ if singular)
  int points = 0;
  bool covariance_ok = false;        ///< false if JᵀJ was singular (errors are then NaN)
  bool optimizer_converged = false;  ///< the Levenberg–Marquardt iteration stopped on a tolerance
  std::string optimizer_status;      ///< its stop in words
  /// A result: beyond the generic checks (optimiser converged, covariance defined and well
  /// conditioned, finite errors), 0 < A0 ≤ 1, 0 < t0 ≤ 10 × the recorded time span and determined
  /// (error < t0), and t_d inside the record (from one frame interval before the first frame to the
  /// last frame). `reason`: why not ("" for a result).
  bool converged = false;
  std::string reason;
};

/// The model value at t.
double purging_law(double t, double A0, double t0, double td);

/// Fits the law to y(t) (y = Δr/R_o). Starts from the best point of a grid over (t_d, t_0) with
/// A_0 solved linearly, then refines all three by Levenberg–Marquardt; standard errors from the
/// covariance s² (JᵀJ)⁻¹ with s² = RSS / (n − 3). Throws InputError with fewer than 4 points, or
/// when y is never positive (no purged zone to fit). A width that does not grow (no purging in the
/// record) gives a non-result (converged = false).
PurgingFit fit_purging(const std::vector<double>& t, const std::vector<double>& y);

}  // namespace demix::imaging
