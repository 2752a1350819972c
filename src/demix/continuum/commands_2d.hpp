#pragma once
// `demix continuum solve2d` and `fit2d`, as library calls: the 2-D model [7.1]/[6.22] on the
// fields of a configuration, and its least-squares fit to an analyze grid map. InputError for bad
// input (the command's exit code 2).
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "demix/continuum/config_1d.hpp"
#include "demix/continuum/config_2d.hpp"
#include "demix/continuum/fit2d.hpp"

namespace demix::continuum {

/// The fields of the model from the configuration's [fields] source (the flow projected when
/// asked, the shear mobility set when asked); `report` receives `flow`, `projection`, `mobility`
/// and `shear_rate_max` as the solve2d report has them.
Fields2D load_fields(const Solve2dConfig& c, nlohmann::json& report);

/// Sets the mobility of the 2-D model (Fields2D::mobility) named by `mode`: "none" leaves it unset
/// (w = 1), "shear" sets w = γ̇/γ̇_max from the streamwise mean flow of the analyze grid `path`
/// (shear_mobility_from_grid_map), so that the model diffuses with D w and segregates under gravity
/// [6.22] with s_g w; `out` receives `mobility` and, for shear, `shear_rate_max` (1/s). `option`
/// names the option or key in the error of an unknown mode.
void apply_mobility(const std::string& mode, const std::string& option, const std::string& path,
                    const GridMapLayout& layout, Fields2D& fields, nlohmann::json& out);

/// Solves the model of `c` from uniform phi0 and writes the map (t, x, z, phi_l, phi_s) to c.out
/// and, when asked, the report JSON; the summary line goes to `out` (before the report).
void solve2d_command(const Solve2dConfig& c, std::ostream& out);

/// Fits q, D (and s_g) to the analyze grid map; writes the residual map when asked. Returns the
/// fit JSON (a non-result: "converged": false, one warning on stderr).
nlohmann::json fit2d_command(const Fit2dArgs& a);

}  // namespace demix::continuum
