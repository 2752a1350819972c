#pragma once
// `demix continuum solve` and `fit`, as library calls: the checks of what was given, the numbers,
// and the files written. InputError for bad input (the command's exit code 2).
#include <nlohmann/json.hpp>
#include <string>

#include "demix/continuum/config_1d.hpp"

namespace demix::continuum {

/// Solves the 1-D model [7.1]-[7.3] from uniform φ0: with `steady` the no-flux steady profile
/// (CSV y, phi_l, phi_s), else the frames at 0, t_out, 2 t_out, …, t_end (CSV t, y, phi_l, phi_s;
/// with `index` also t, sigma_bar, mass). Returns the summary line (with its newline).
std::string solve_command(const SolveArgs& a);

/// Fits q, D (and B) to the map (the solver's or an analyze --window one); writes the residual
/// map when asked. Returns the fit JSON (a non-result: "converged": false, one warning on stderr).
nlohmann::json fit_command(const FitArgs& a);

}  // namespace demix::continuum
