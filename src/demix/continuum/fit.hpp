#pragma once
// Least-squares fit of the [7.1] parameters q and D (and optionally the exponent B of
// σ^k_yy = A exp(B|y|)) to a space–time concentration map φ^l(t, y), with standard errors from
// the Jacobian, cov = s² (JᵀJ)⁻¹ with s² = RSS/(m − p), and the residual map.
#include <string>
#include <vector>

#include "demix/continuum/bootstrap.hpp"
#include "demix/continuum/model1d.hpp"

namespace demix::continuum {

/// φ^l on a (time × cell centre) grid: phi[k][j] at times[k], y[j]. NaN marks a cell without data
/// (a bin that held no particles in that window); the fit leaves such cells out of the residual.
struct ConcentrationMap {
  std::vector<double> times, y;
  std::vector<std::vector<double>> phi;
};

/// The column names a map is read from: the solver's own output (t, y, phi_l), or a space–time map
/// of `demix analyze --window` (t = window centre, bin_center, phi_<species>).
struct MapColumns {
  std::string time = "t", position = "y", phi = "phi_l";
  /// The columns of an `analyze --window` map for the (large) species `species`.
  static MapColumns analyze(const std::string& species);
};

/// Reads a map CSV (rows in any order, every (t, y) pair exactly once; a `nan` concentration is a
/// cell without data). Throws InputError naming the file and line otherwise.
ConcentrationMap read_map(const std::string& path, const MapColumns& columns = {});

/// ρ(y) = ρ_m ⟨f_mix⟩ and σ^k_yy(y) = ⟨sigma_k_yy⟩ from the columns f_mix and sigma_k_yy of an
/// `analyze --window` map, averaged over the windows at the bin centres: a window in which the bin
/// is empty (f_mix = 0) counts 0 for both, other NaN cells are skipped. Throws InputError if a bin
/// holds no particles in any window (ρ = 0).
StressProfile profile_from_map(const std::string& path, const MapColumns& columns, double rho_material);

/// Number of cells of the map that hold data (not NaN).
int defined_cells(const ConcentrationMap& map);

/// CSV text of a map: columns t, y, phi_l, phi_s, 17 significant digits.
std::string map_csv(const ConcentrationMap& map);

/// CSV text of the residual map: columns t, y, phi_l_data, phi_l_model, residual (data − model).
std::string residual_csv(const ConcentrationMap& data, const ConcentrationMap& model);

struct FitSetup {
  StressProfile profile = StressProfile::exponential(1.0, 0.0, 1.0);
  double width = 0.0;  ///< W; 0: inferred from the map's cell centres
  double phi0 = -1.0;  ///< uniform initial φ^l; < 0: the mean of the map over all frames
  /// Start the model from the map's first frame at its time (empty cells: the frame's mean) and fit
  /// the later frames, instead of a uniform φ0 at t = 0.
  bool from_first_frame = false;
  double q0 = 0.0, d0 = 0;  ///< starting values (D0 > 0)
  bool fit_b = false;       ///< also fit B (needs an analytic profile)
  IntegratorOptions integrator;
  /// Moving-block bootstrap over the fitted frames (bootstrap.hpp); off (0 replicates) unless
  /// asked for. Each replicate is refitted from the best-fit values with the same setup.
  BootstrapOptions bootstrap = {0, 0, 1};
};

struct FitResult {
  std::vector<std::string> names;  ///< "q", "D"[, "B"]
  /// Reported values and standard errors: the optimum for a result, NaN for a non-result.
  std::vector<double> values, std_errors;
  /// The optimiser's own values and standard errors (NaN where undefined), kept for a non-result.
  std::vector<double> raw_values, raw_std_errors;
  std::vector<std::vector<double>> covariance;  ///< s² (JᵀJ)⁻¹ at the raw optimum
  double condition = 0;                         ///< condition number of the scaled JᵀJ (∞ if singular)
  double rss = 0, residual_std = 0;             ///< Σ r², sqrt(RSS/dof)
  double residual_rms = 0;                      ///< sqrt(RSS/points)
  int points = 0, dof = 0, evaluations = 0;
  int missing = 0;  ///< cells of the map without data (NaN), left out of the residual
  /// Lag-1 autocorrelation r of the residuals between consecutive frames of the same cell, and
  /// sqrt((1 + r)/(1 − r)) (1 for r ≤ 0): the factor by which correlated residuals (an AR(1)
  /// model) widen the standard errors, which assume independent ones.
  double residual_autocorrelation = 0, std_error_inflation = 1;
  /// A result (fit/verdict.hpp, fit_common.hpp): optimiser converged, covariance defined and well
  /// conditioned, errors finite, D inside the range the map resolves and determined. `reason`:
  /// why not ("" for a result).
  bool converged = false;
  std::string reason;
  bool optimizer_converged = false;  ///< the Levenberg–Marquardt iteration stopped on a tolerance
  std::string optimizer_status;      ///< its stop in words
  double phi0 = 0, width = 0;        ///< mean initial φ^l, W
  int fitted_frames = 0;             ///< frames in the residual (all, or all but the first)
  ConcentrationMap model, residual;  ///< raw-optimum model and data − model (NaN where no data)
  /// Block-bootstrap spread of (q, D[, B]) over time-block resamples of the residual rows (its
  /// block length and lag-1 autocorrelation also without replicates; no replicates are drawn for
  /// a non-result).
  BootstrapResult bootstrap;
};

FitResult fit_map(const ConcentrationMap& map, const FitSetup& setup);

/// The model map for given parameters on the map's grid (the forward problem of the fit).
ConcentrationMap model_map(const ConcentrationMap& grid, const StressProfile& profile, double width, double phi0,
                           double q, double d, const IntegratorOptions& opt);
/// The same from the cell values `initial` at time `t_start` (≤ the map's first time).
ConcentrationMap model_map(const ConcentrationMap& grid, const StressProfile& profile, double width,
                           const std::vector<double>& initial, double t_start, double q, double d,
                           const IntegratorOptions& opt);

}  // namespace demix::continuum
