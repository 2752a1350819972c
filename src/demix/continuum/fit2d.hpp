#pragma once
// Least-squares fit of the combined 2-D model (model2d.hpp) to a space–time map of cells,
// φ^l(t_k, x_i, z_m) — the output of `demix analyze … --grid r,z|y,z --window DT`:
//   ∂φ/∂t + ∇·( φ u + φ(1−φ) v_seg − D ∇φ ) = 0,  v_seg = q (1/ρ) ∇σ^k + s_g ê_z
// ([6.16]/[7.1] with the [6.22] gravity term), fitting q and D and optionally s_g = g cos ζ / c_D,
// with ρ, σ^k and the mean flow u given (the DEM's, time-averaged, the flow projected onto a
// discretely divergence-free field as solve2d does). Levenberg–Marquardt on (q/q0, ln D[, s_g/s0]),
// standard errors s² (JᵀJ)⁻¹ and, optionally, the moving-block bootstrap over frames
// (bootstrap.hpp) whose rows are the frames' cells.
#include <string>
#include <vector>

#include "demix/continuum/bootstrap.hpp"
#include "demix/continuum/fv.hpp"
#include "demix/continuum/model2d.hpp"

namespace demix::continuum {

/// φ^l on (frames × cells): phi[k][c] at times[k], cell c = m·nx + i (Model2D's index); NaN: no
/// data.
struct Map2D {
  std::vector<double> times;
  std::vector<std::vector<double>> phi;
};

/// The cells of an analyze grid map: the grid (ranges from the <axis>_lo/_hi columns, counts from
/// the distinct centres; geometry axisymmetric for r, planar for y) and its column names.
struct GridMapLayout {
  Grid2D grid;
  std::string x_center, z_center = "z_center";
};

/// The layout of an analyze `--grid r,z` or `--grid y,z` map (with or without --window).
GridMapLayout grid_map_layout(const std::string& path);

/// Reads φ from the column `phi` of an analyze `--grid … --window` map (t, <x>_center, z_center):
/// every (t, cell) once; `nan` = no data. Throws InputError naming the file and line otherwise.
Map2D read_grid_map(const std::string& path, const GridMapLayout& layout, const std::string& phi);

/// Time-averaged fields of a windowed grid map, per cell over the windows: ρ = ρ_m ⟨f_mix⟩ and
/// σ^k = ⟨σ⟩ (a window in which the cell is empty, f_mix = 0, counts 0 for both, as
/// profile_from_map), and, when columns.velocity, the f_mix-weighted mean velocity
/// Σ f u / Σ f (columns ux, uz). A cell empty in every window is an InputError.
Fields2D fields_from_grid_map(const std::string& path, const GridMapLayout& layout, double rho_material,
                              const FieldColumns& columns);

/// The shear rate of each cell from the time-averaged (f_mix-weighted) streamwise velocity of a
/// windowed grid map: r–z, ω = u_theta / r and γ̇ = r |∇ω| = r sqrt((∂ω/∂r)² + (∂ω/∂z)²); y–z,
/// γ̇ = |∇u| of u_mix (x streamwise). Central differences between cell centres, one-sided at the
/// edges of the grid.
std::vector<double> shear_rate_from_grid_map(const std::string& path, const GridMapLayout& layout);

/// The shear mobility of the 2-D model (Fields2D::mobility) on the cells of an analyze grid map,
/// w = γ̇/γ̇_max with γ̇ of shear_rate_from_grid_map: the model then diffuses with D w and
/// segregates under gravity [6.22] with s_g w, both vanishing where the bed moves rigidly.
struct ShearMobility {
  std::vector<double> w;  ///< per cell (Model2D's index), 0 ≤ w ≤ 1
  double rate_max = 0.0;  ///< γ̇_max, 1/s
};

/// The shear mobility of `path` (a windowed or single analyze grid map); an InputError if its
/// streamwise mean flow does not shear anywhere (γ̇ = 0 in every cell).
ShearMobility shear_mobility_from_grid_map(const std::string& path, const GridMapLayout& layout);

struct Fit2DSetup {
  Grid2D grid;
  Fields2D fields;                ///< ρ, σ^k and the mean flow (cell velocities or a streamfunction)
  double phi0 = -1.0;             ///< uniform initial φ; < 0: the mean of the map's defined cells
  bool from_first_frame = false;  ///< start from the first frame (empty cells: its mean)
  double q0 = 0.0, d0 = 0.0;      ///< starting values (D0 > 0)
  double s0 = 0.0;                ///< s_g: its starting value (fit_gravity) or its fixed value
  bool fit_gravity = false;       ///< also fit s_g
  IntegratorOptions integrator;   ///< dt_max 0: 1/20 of the smallest frame interval
  BootstrapOptions bootstrap = {0, 0, 1};
};

struct Fit2DResult {
  std::vector<std::string> names;  ///< "q", "D"[, "s_g"]
  /// Reported values and standard errors: the optimum for a result, NaN for a non-result.
  std::vector<double> values, std_errors;
  /// The optimiser's own values and standard errors (NaN where undefined), kept for a non-result.
  std::vector<double> raw_values, raw_std_errors;
  std::vector<std::vector<double>> covariance;  ///< s² (JᵀJ)⁻¹ at the raw optimum
  double condition = 0;                         ///< condition number of the scaled JᵀJ (∞ if singular)
  double rss = 0, residual_std = 0, residual_rms = 0;
  /// RMS of (data − its mean over the fitted cells): the no-segregation baseline φ = const.
  double baseline_rms = 0;
  int points = 0, dof = 0, evaluations = 0, missing = 0, fitted_frames = 0;
  double residual_autocorrelation = 0, std_error_inflation = 1;
  /// A result (as FitResult: fit_common.hpp): optimiser converged, covariance defined and well
  /// conditioned, errors finite, D inside the range the map resolves and determined. `reason`:
  /// why not ("" for a result).
  bool converged = false;
  std::string reason;
  bool optimizer_converged = false;
  std::string optimizer_status;
  double phi0 = 0;
  Map2D model, residual;  ///< at the raw optimum
  BootstrapResult bootstrap;
};

Fit2DResult fit_map2d(const Map2D& map, const Fit2DSetup& setup);

/// The model map at the map's times from `initial` at t_start (the forward problem of the fit).
Map2D model_map2d(const Map2D& times, const Grid2D& grid, const Fields2D& fields, const Model2DParams& p,
                  const std::vector<double>& initial, double t_start, const IntegratorOptions& opt);

/// CSV text: t, x, z, phi_l_data, phi_l_model, residual (x is y or r).
std::string residual_csv2d(const Grid2D& grid, const Map2D& data, const Map2D& model);

}  // namespace demix::continuum
