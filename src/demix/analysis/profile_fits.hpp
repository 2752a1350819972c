#pragma once
// Fits of measured profiles (docs/analysis.md, "Profile fits"): the columns of a profile CSV that
// `demix analyze` wrote (ours or from a LAMMPS dump), fitted with the project's one
// Levenberg–Marquardt solver and the same verdict as every other fit (fit/verdict.hpp):
//   exp            y = A exp(B |x − x0|)                     σ^k_yy across the chute (Fig 6.5)
//   offset_exp     y = C − A exp(B |x − x0|)                 σ^c_yy across the chute (Fig 6.5)
//   proportional   y = B x                                   R^{c,l} − R^{k,l} = B φ^s (Fig 7.1, [7.1])
//   wall_layering  y = f_inf + a exp(−d/λ) + b exp(−d/ξ) cos(2π d/p + δ),  d = |x − x_wall|
//                  the concentration next to a wall: a monotonic part f_exp (a, λ) and the
//                  damped oscillation f_osc (b, ξ, p, δ) of the particle layers (Fig 6.10)
// The y column may be the difference of two columns (--y R_c_3mm --minus R_k_3mm). Rows with a
// non-finite x or y (empty bins: `nan`) are left out and counted.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "demix/analysis/curve_fit.hpp"
#include "demix/core/enum_names.hpp"

namespace demix::analysis {

enum class ProfileModel { exp, offset_exp, proportional, wall_layering };

inline constexpr std::array<NamedValue<ProfileModel>, 4> kProfileModelNames{
    {{"exp", ProfileModel::exp},
     {"offset_exp", ProfileModel::offset_exp},
     {"proportional", ProfileModel::proportional},
     {"wall_layering", ProfileModel::wall_layering}}};

/// The formula of a model in words (as written in the JSON).
std::string profile_model_formula(ProfileModel m);

/// y = A exp(B |x − x0|): parameters A, B. Start from a straight line through log y (where every
/// y > 0) or else a grid over B with A by linear least squares.
CurveFit fit_exp_abs(const std::vector<double>& x, const std::vector<double>& y, double x0);
/// y = C − A exp(B |x − x0|): parameters C, A, B. Start: a grid over B with C, A by linear least
/// squares. A profile that is a straight line in |x − x0| has no finite B (A → ∞, B → 0): not a
/// result.
CurveFit fit_offset_exp_abs(const std::vector<double>& x, const std::vector<double>& y, double x0);
/// y = B x: parameter B (linear; the same verdict).
CurveFit fit_proportional(const std::vector<double>& x, const std::vector<double>& y);
/// The wall-layering form above with d = |x − x_wall|: parameters f_inf, a, lambda, b, xi, p,
/// delta. `period` is the expected layer spacing (about a particle diameter) that seeds the grid
/// over p; λ, ξ and p must be positive and determined, and p must lie between two point
/// spacings and the range of d covered (what the data can resolve).
CurveFit fit_wall_layering(const std::vector<double>& x, const std::vector<double>& y, double x_wall, double period);

/// `demix analyze profile-fit CSV …`: what is fitted and where the results go.
struct ProfileFitArgs {
  std::string input;  ///< the profile CSV (a `demix analyze` table)
  std::string x = "bin_center";
  std::string y;      ///< the column fitted
  std::string minus;  ///< optional: fit y − minus
  std::string model = "exp";
  double center = 0.0;        ///< x0 of exp/offset_exp; x_wall of wall_layering
  double period = 0.0;        ///< wall_layering: the expected layer spacing, m (required, > 0)
  std::vector<double> range;  ///< LO HI: only the rows with LO <= x <= HI
  std::string out;            ///< the fit JSON
  std::string curve;          ///< optional: CSV of x, y, the model and the residual per point
};

/// Reads the table, fits, writes `out` (and `curve`) and returns the summary line. InputError for
/// bad options, a missing column or too few points; a fit that is not a result is written with
/// converged false and a reason (and warned about), not an error.
std::string profile_fit_command(const ProfileFitArgs& a);

}  // namespace demix::analysis
