#pragma once
// The TOML configuration of `demix continuum solve2d` (docs/input.md): the combined 2-D model
// [7.1]/[6.22] on a planar (y-z) or axisymmetric (r-z) grid, read strictly into plain values.
// Tables: [grid] geometry, x, nx, z, nz; [model] q, D, phi0; [gravity] s_g, or g, incline_deg,
// c_D; [fields] one source of σ^k and ρ (file, grid, profile or sigma_k_exp with rho) and its
// options; [time] t_end, t_out, t_first, dt, scheme; [output] file, report. Every error names the
// file, line, key, value and what is allowed (InputError).
#include <string>
#include <vector>

#include "demix/continuum/fv.hpp"
#include "demix/continuum/model2d.hpp"

namespace demix::continuum {

/// Where σ^k, ρ (and a mean flow) of the 2-D model come from ([fields]).
struct Fields2DSource {
  enum class Kind { file, grid, profile, sigma_k_exp };
  Kind kind = Kind::sigma_k_exp;
  std::string path;                  ///< fields.csv (file), cells.csv (grid) or profile.csv (profile)
  std::string sigma = "sigma_k_yy";  ///< grid: the column taken as σ^k
  bool flow = true;                  ///< grid: take the mean flow
  std::vector<double> sigma_exp;     ///< sigma_k_exp: A (Pa), B (1/m)
  double rho = 0.0;                  ///< sigma_k_exp: constant ρ, kg/m^3
  double rho_material = 2520.0;      ///< ρ = ρ_m f_mix, kg/m^3
  bool project_flow = false;         ///< project the flow onto a divergence-free field
  std::string mobility = "none";     ///< none | shear (grid only)
  std::string grid_where;            ///< grid: "FILE:LINE" of the key, for messages
};

/// The output frames and the time stepping ([time]).
struct Time2D {
  double t_end = 0.0, t_out = 0.0, t_first = 0.0;
  bool has_first = false;  ///< frames at 0, t_first, t_first + t_out, … (else 0, t_out, 2 t_out, …)
  IntegratorOptions integrator;
};

struct Solve2dConfig {
  std::string file;  ///< the configuration, for messages
  Grid2D grid;
  Model2DParams model;
  double phi0 = 0.5;
  Fields2DSource fields;
  Time2D time;
  std::string out, report;  ///< the map CSV and the optional report JSON
};

/// The command-line options that override keys of the file (empty: the file's).
struct Solve2dOverrides {
  std::string out, mobility;
};

/// Reads and checks the configuration `file`.
Solve2dConfig load_solve2d_config(const std::string& file, const Solve2dOverrides& cli = {});

}  // namespace demix::continuum
