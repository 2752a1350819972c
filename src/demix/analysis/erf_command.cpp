// `analyze erf` (derived_commands.hpp): ω(r, z) of the split-bottom cell, the erf fit [2.1] of
// ω/Ω per height and the band-centre prediction [2.2].
#include <fmt/format.h>

#include <cmath>

#include "demix/analysis/derived_commands.hpp"
#include "demix/analysis/fit_json.hpp"
#include "demix/analysis/shear_band.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"
#include "demix/fit/report.hpp"

namespace demix::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The grid of ω(r, z) over the window.
OmegaGrid omega_grid(const Dataset& d, const DerivedOutput& o, const ErfArgs& a) {
  OmegaGridOptions go;
  go.cx = a.center[0];
  go.cy = a.center[1];
  go.r_bins = a.r_bins;
  go.r_lo = a.r_range[0];
  go.r_hi = a.r_range[1];
  go.z_bins = a.z_bins;
  go.z_lo = a.z_range[0];
  go.z_hi = a.z_range[1];
  go.include_fixed = o.include_fixed;
  go.t_from = o.from;
  go.t_to = o.to;
  return compute_omega_grid(d, go);
}

/// The ω(r, z) grid CSV: z_center, r_lo, r_hi, r_center, omega, omega_ratio, u_theta, frames.
NumericTable omega_grid_table(const OmegaGrid& g, double omega) {
  NumericTable gt;
  gt.head = {"z_center", "r_lo", "r_hi", "r_center", "omega", "omega_ratio", "u_theta", "frames"};
  for (std::size_t j = 0; j < g.z_center.size(); ++j)
    for (std::size_t k = 0; k < g.r_center.size(); ++k)
      gt.rows.push_back({g.z_center[j], g.r_lo[k], g.r_hi[k], g.r_center[k], g.omega[j][k], g.omega[j][k] / omega,
                         g.u_theta[j][k], static_cast<double>(g.frames[j][k])});
  return gt;
}

}  // namespace

void check_erf_args(const ErfArgs& a) {
  if (!std::isfinite(a.omega) || a.omega == 0.0)
    throw InputError(
        fmt::format("--omega {}: required, the rotation rate Ω of the inner part, rad/s (non-zero)", a.omega));
  if (a.r_range.size() != 2) throw InputError("--r-range LO HI is required");
  if (a.z_range.size() != 2) throw InputError("--z-range LO HI is required");
  if (std::isfinite(a.fill_height) != std::isfinite(a.split))
    throw InputError("--fill-height H and --split RS go together (the prediction [2.2] needs both)");
  if (std::isfinite(a.split) && !(a.split > a.fill_height && a.fill_height > 0))
    throw InputError(fmt::format("--fill-height {} --split {}: need 0 < H < R_s", a.fill_height, a.split));
}

std::string erf_command(const Dataset& d, const DerivedOutput& o, const ErfArgs& a) {
  check_erf_args(a);
  const OmegaGrid g = omega_grid(d, o, a);
  NumericTable t;
  t.head = {"z_lo",  "z_hi",   "z_center",     "R_c",      "R_c_err",  "W",
            "W_err", "points", "residual_std", "R_c_pred", "converged"};
  int fitted = 0;
  nlohmann::json slices = nlohmann::json::array();
  for (std::size_t j = 0; j < g.z_center.size(); ++j) {
    std::vector<double> y;
    for (double w : g.omega[j]) y.push_back(w / a.omega);
    const ShearBandFit f = fit_shear_band(g.r_center, y);
    fitted += f.converged;
    if (!f.converged) fit::warn_not_a_result(fmt::format("analyze erf: slice z = {:.4g} m", g.z_center[j]), f.reason);
    const double pred =
        std::isfinite(a.split) ? predicted_band_centre(g.z_center[j] - a.base, a.fill_height, a.split) : kNaN;
    t.rows.push_back({g.z_lo[j], g.z_hi[j], g.z_center[j], f.Rc, f.Rc_err, f.W, f.W_err, static_cast<double>(f.points),
                      f.residual_std, pred, f.converged ? 1.0 : 0.0});
    slices.push_back(erf_slice_json(g.z_lo[j], g.z_hi[j], g.z_center[j], f, pred));
  }
  if (!a.grid.empty()) write_file_atomically(a.grid, table_csv_text(omega_grid_table(g, a.omega)));
  write_file_atomically(o.out, table_csv_text(t));
  if (!a.json.empty()) {
    const nlohmann::json j = {{"formula", "omega/Omega = 1/2 - 1/2 erf((r - R_c)/W)"},
                              {"omega", a.omega},
                              {"r_range", a.r_range},
                              {"frames", g.frame_count},
                              {"slices", slices}};
    write_file_atomically(a.json, j.dump(2) + "\n");
  }
  return fmt::format("erf: {} frames, {} of {} slices fitted → {}", g.frame_count, fitted, g.z_center.size(), o.out);
}

}  // namespace demix::analysis
