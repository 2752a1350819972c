#pragma once
// The shear band of the circular split-bottom cell (SPEC §2.1, §3.3): the mean angular velocity
// ω̄(r, z) on an r–z grid, the erf law [2.1]
//   ω̄/Ω = 1/2 − 1/2 erf((r − R_c)/W)
// fitted at each height → R_c(z), W(z) with standard errors, and Unger's prediction [2.2]
//   z = H − R_c [1 − (R_s/R_c)(1 − (H/R_s)^{5/2})]^{2/5},
// solved for R_c(z) (R_c = R_s at the base z = 0, R_s (1 − (H/R_s)^{5/2}) at the free surface).
#include <limits>
#include <string>
#include <vector>

#include "demix/analysis/curve_fit.hpp"
#include "demix/analysis/dataset.hpp"

namespace demix::analysis {

/// [2.1]: ω/Ω at radius r for a band centred at R_c of width W.
double shear_band_profile(double r, double Rc, double W);

/// [2.2] solved for R_c at height z above the base (fill height H, split radius R_s), by bisection
/// on R_c ∈ [R_s (1 − (H/R_s)^{5/2}), R_s], where z(R_c) is monotonic. NaN unless 0 ≤ z ≤ H < R_s.
double predicted_band_centre(double z, double H, double Rs);

struct OmegaGridOptions {
  double cx = 0.0, cy = 0.0;  ///< the rotation axis (parallel to z) passes here
  int r_bins = 1;
  double r_lo = 0.0, r_hi = 1.0;  ///< shells in r (exact sphere–shell partial volumes)
  int z_bins = 1;
  double z_lo = 0.0, z_hi = 1.0;  ///< slices in z: a particle belongs to the slice of its centre
  bool include_fixed = false;
  double t_from = -std::numeric_limits<double>::infinity();
  double t_to = std::numeric_limits<double>::infinity();
};

/// ω̄ on the grid, [3.17] applied to the particles' own angular velocity about the axis,
/// ω_i = u_θ,i / r_i (u_θ,i = ((x_i − c) × v_i)_z / r_i): per frame Σ_i ω_i V_ik / Σ_i V_ik over the
/// particles whose centre is in the slice (V_ik: the part of i in shell k), then averaged over the
/// frames in which the cell holds particles. A rigid rotation at Ω gives ω̄ = Ω exactly.
struct OmegaGrid {
  std::vector<double> r_lo, r_hi, r_center, z_lo, z_hi, z_center;
  std::vector<std::vector<double>> omega;    ///< [z][r], rad/s; NaN where no particle
  std::vector<std::vector<double>> u_theta;  ///< [z][r], m/s, the same average of u_θ
  std::vector<std::vector<int>> frames;      ///< [z][r]: frames in which the cell held particles
  int frame_count = 0;
};

/// Throws InputError for a bad grid (bins < 1, empty ranges, r_lo < 0) or an empty time window.
OmegaGrid compute_omega_grid(const Dataset& d, const OmegaGridOptions& o);

struct ShearBandFit {
  /// Reported [2.1] parameters and standard errors, m: NaN unless the fit is a result.
  double Rc = std::numeric_limits<double>::quiet_NaN(), W = std::numeric_limits<double>::quiet_NaN();
  double Rc_err = std::numeric_limits<double>::quiet_NaN(), W_err = std::numeric_limits<double>::quiet_NaN();
  /// The optimiser's own R_c, W and errors (NaN only where no fit was made or undefined).
  double Rc_raw = std::numeric_limits<double>::quiet_NaN(), W_raw = std::numeric_limits<double>::quiet_NaN();
  double Rc_err_raw = std::numeric_limits<double>::quiet_NaN(), W_err_raw = std::numeric_limits<double>::quiet_NaN();
  double residual_std = std::numeric_limits<double>::quiet_NaN();
  /// The radii of the first and last shell fitted, m.
  double r_lo = std::numeric_limits<double>::quiet_NaN(), r_hi = std::numeric_limits<double>::quiet_NaN();
  int points = 0;
  bool ok = false;  ///< the fit is a result (the same as converged)
  bool converged = false;
  std::string reason;  ///< why the fit is not a result ("" for a result)
};

/// Fits [2.1] to y = ω̄/Ω at radii r (non-finite points skipped): R_c and W from the best of a grid
/// (R_c over the radii, W log-spaced), refined by Levenberg–Marquardt; standard errors from
/// s² (JᵀJ)⁻¹. The fit is a result (fit/verdict.hpp) when, beyond the generic checks (optimiser
/// converged, covariance defined and well conditioned), W > 0, R_c lies inside the fitted r-range
/// [r_min, r_max], W ≤ r_max − r_min and W is determined (error < W): a flat or rising ω̄ (no band
/// in the range) is not. With fewer than 3 points no fit is made. Otherwise, or for a non-result,
/// the reported values are NaN and `reason` says why.
ShearBandFit fit_shear_band(const std::vector<double>& r, const std::vector<double>& y);

}  // namespace demix::analysis
