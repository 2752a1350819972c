#pragma once
// What the user gives `demix continuum solve`, `fit` and `fit2d` (options or keys of a --config
// TOML file, option_file.hpp), as plain values, and their checks. The commands' numbers: the
// 1-D kinetic-stress model [7.1]-[7.3], its least-squares fit, and the fit of the 2-D model [6.22].
#include <string>
#include <vector>

#include "demix/continuum/bootstrap.hpp"
#include "demix/continuum/fv.hpp"
#include "demix/continuum/model1d.hpp"
#include "demix/continuum/option_file.hpp"

namespace demix::continuum {

/// The kinetic stress of the 1-D model: analytic (--sigma-k-exp A B with --rho) or a profile CSV.
struct ProfileArgs {
  std::vector<double> sigma_exp;  ///< A (Pa), B (1/m)
  std::string profile;            ///< an analyze profile CSV, or a --window map (its time averages)
  double rho = 0.0, rho_material = 2520.0;

  /// Whether --sigma-k-exp or --profile was given.
  [[nodiscard]] bool given() const { return !profile.empty() || !sigma_exp.empty(); }
  /// The profile σ^k_yy(y), ρ(y); InputError for both or neither given, or ρ <= 0.
  [[nodiscard]] StressProfile make() const;
};

/// "bdf2" or "euler"; otherwise InputError naming --scheme.
TimeScheme parse_scheme(const std::string& s);

/// The bootstrap options of fit and fit2d as given (--bootstrap, --block-length,
/// --bootstrap-scheme, --bootstrap-seed).
struct BootstrapArgs {
  int bootstrap = 50, block_length = 0, bootstrap_seed = 1;
  std::string bootstrap_scheme = "cells";

  /// The block-bootstrap options (bootstrap.hpp), checked.
  [[nodiscard]] BootstrapOptions options() const;
};

/// The start of the model shared by fit and fit2d (--phi0, --start-from-first-frame, --dt).
struct StartArgs {
  double phi0 = -1, dt = 0;
  bool first_frame = false;

  /// InputError if --phi0 and --start-from-first-frame are both given.
  void check() const;
  /// InputError if --dt < 0.
  void check_dt() const;
};

/// `continuum solve`: the 1-D model from uniform φ0, to t_end or the steady state.
struct SolveArgs {
  ProfileArgs prof;
  double width = 0, q = 0, d = 0, drift = 0, t_end = -1, t_out = 0, dt = 0, phi0 = 0.5;
  int cells = 0;
  bool steady = false;
  std::string out, index, scheme = "bdf2", config;
  OptionFile keys;  ///< which options were given, and from where
};

/// `continuum fit`: q, D (and B) of the 1-D model fitted to a concentration map.
struct FitArgs {
  ProfileArgs prof;
  std::string map, residuals, species, config;
  double width = 0, q0 = 0, d0 = 0;
  bool fit_b = false;
  StartArgs start;
  BootstrapArgs boot;
  OptionFile keys;
};

/// `continuum fit2d`: q, D (and s_g) of the 2-D model fitted to an analyze grid map.
struct Fit2dArgs {
  std::string map, species, sigma = "sigma_k_yy", flow = "projected", residuals, config, mobility = "none";
  double q0 = 0, d0 = 0, s0 = 0, rho_material = 2520.0;
  bool fit_gravity = false;
  StartArgs start;
  BootstrapArgs boot;
  OptionFile keys;
};

/// Throws unless `mode` names a mobility of the 2-D model (none | shear); `option` names the
/// option or key.
void check_mobility(const std::string& mode, const std::string& option);

}  // namespace demix::continuum
