// `demix continuum`: the continuum segregation models of SPEC §4 — `solve` (1-D kinetic-stress
// model [7.1]-[7.3]), `fit` (least-squares q, D to a concentration map: the solver's own or a
// space-time map of `demix analyze --window`) and `solve2d` (the combined 2-D model with [6.22]
// gravity segregation, configured by TOML). `solve` and `fit` also read their options from a TOML
// file (`--config`), strictly; the command line overrides the file. The options are declared here;
// their checks, the numbers and the files written are the library's (demix/continuum/commands_*.hpp).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "demix/continuum/commands_1d.hpp"
#include "demix/continuum/commands_2d.hpp"
#include "demix/core/atomic_file.hpp"

namespace demix::app {

namespace {

namespace dc = demix::continuum;

/// A fit's JSON on stdout, or in `file` when given (written atomically).
void print_fit(const nlohmann::json& fit, const std::string& file) {
  const std::string text = fit.dump(2) + '\n';
  if (file.empty()) {
    std::cout << text;
  } else {
    write_file_atomically(file, text);
  }
}

/// Option `name` of `cmd`, also the key of a --config file (dc::OptionFile).
template <typename T>
CLI::Option* keyed(CLI::App* cmd, dc::OptionFile& keys, const std::string& name, T& var, const std::string& help,
                   std::string unit = "", std::vector<std::string> allowed = {}) {
  CLI::Option* opt = cmd->add_option(name, var, help);
  keys.bind(
      name, var, [opt] { return opt->count() > 0; }, std::move(unit), std::move(allowed));
  return opt;
}

/// Flag `name` of `cmd`, also the key of a --config file.
CLI::Option* keyed_flag(CLI::App* cmd, dc::OptionFile& keys, const std::string& name, bool& var,
                        const std::string& help) {
  CLI::Option* opt = cmd->add_flag(name, var, help);
  keys.bind(name, var, [opt] { return opt->count() > 0; });
  return opt;
}

/// The kinetic-stress options of solve and fit.
void add_profile_options(CLI::App* cmd, dc::OptionFile& keys, dc::ProfileArgs& p) {
  keyed(cmd, keys, "--sigma-k-exp", p.sigma_exp, "Analytic kinetic stress sigma^k_yy = A exp(B|y|): A (Pa) B (1/m)",
        "Pa, 1/m")
      ->expected(2);
  keyed(cmd, keys, "--rho", p.rho, "Constant bulk density for --sigma-k-exp, kg/m^3", "kg/m^3");
  keyed(cmd, keys, "--profile", p.profile,
        "Profile CSV (columns bin_center, sigma_k_yy, rho or f_mix; an analyze --window map: "
        "its time averages)");
  keyed(cmd, keys, "--rho-material", p.rho_material, "Material density for f_mix, kg/m^3 (default 2520)", "kg/m^3");
}

/// The four bootstrap options of fit and fit2d, with the help texts of the replicates, block
/// length and seed.
void add_bootstrap_options(CLI::App* cmd, dc::OptionFile& keys, dc::BootstrapArgs& b,
                           const std::string& replicates_help, const std::string& block_length_help,
                           const std::string& seed_help) {
  keyed(cmd, keys, "--bootstrap", b.bootstrap, replicates_help);
  keyed(cmd, keys, "--block-length", b.block_length, block_length_help);
  keyed(cmd, keys, "--bootstrap-scheme", b.bootstrap_scheme,
        "Bootstrap resampling: cells (default: each cell's whole residual series, random sign) "
        "or blocks (moving blocks of consecutive frames)",
        "", {"cells", "blocks"});
  keyed(cmd, keys, "--bootstrap-seed", b.bootstrap_seed, seed_help);
}

/// The start of the model shared by fit and fit2d.
void add_start_options(CLI::App* cmd, dc::OptionFile& keys, dc::StartArgs& s) {
  keyed(cmd, keys, "--phi0", s.phi0, "Uniform initial phi_l (default: the map's mean)");
  keyed_flag(cmd, keys, "--start-from-first-frame", s.first_frame,
             "Start the model from the map's first frame at its time and fit the later frames");
  keyed(cmd, keys, "--dt", s.dt, "Largest time step, s (default: 1/20 of the frame interval)", "s");
}

/// The options of solve2d (the rest is its TOML configuration).
struct Solve2dCommandOptions {
  std::string config;
  dc::Solve2dOverrides overrides;  ///< --out, --mobility
};

}  // namespace

void add_continuum_command(CLI::App& app, Action& action) {
  CLI::App* top = app.add_subcommand("continuum", "Continuum segregation models (SPEC section 4)");
  top->require_subcommand(1);
  const std::string config_help =
      "TOML file with options as keys (the long name, dashes as underscores: t_end = 5.0); the "
      "command line overrides it";

  auto so = std::make_shared<dc::SolveArgs>();
  dc::OptionFile& sk = so->keys;
  CLI::App* solve = top->add_subcommand("solve", "Solve the 1-D kinetic-stress model [7.1]-[7.3]");
  solve->add_option("--config", so->config, config_help);
  keyed(solve, sk, "--width", so->width, "Cell width W, m (domain -W/2..W/2)", "m");
  keyed(solve, sk, "--cells", so->cells, "Number of finite-volume cells");
  add_profile_options(solve, sk, so->prof);
  keyed(solve, sk, "--q", so->q, "Segregation coefficient q = B/c_D, s", "s");
  keyed(solve, sk, "--D", so->d, "Diffusivity D = d/c_D, m^2/s", "m^2/s");
  keyed(solve, sk, "--drift", so->drift, "Extra constant segregation speed toward +y, m/s (Gray-Thornton [6.22])",
        "m/s");
  keyed(solve, sk, "--phi0", so->phi0, "Uniform initial phi_l (default 0.5 [7.2])");
  keyed(solve, sk, "--t-end", so->t_end, "End time, s", "s");
  keyed(solve, sk, "--t-out", so->t_out, "Output interval, s (default t_end/100)", "s");
  keyed(solve, sk, "--dt", so->dt, "Largest time step, s (default t_out/10)", "s");
  keyed(solve, sk, "--scheme", so->scheme, "bdf2 (default) or euler", "", {"bdf2", "euler"});
  keyed_flag(solve, sk, "--steady", so->steady, "Compute the steady no-flux profile directly");
  keyed(solve, sk, "--out", so->out, "Output CSV (t, y, phi_l, phi_s; with --steady: y, phi_l, phi_s)");
  keyed(solve, sk, "--index", so->index, "Also write the segregation index CSV (t, sigma_bar, mass)");
  solve->callback([so, &action] {
    action = [so] {
      so->keys.apply(so->config);
      return so->keys.run([&] {
        std::cout << dc::solve_command(*so);
        return 0;
      });
    };
  });

  auto fo = std::make_shared<dc::FitArgs>();
  dc::OptionFile& fk = fo->keys;
  CLI::App* fit = top->add_subcommand("fit", "Least-squares fit of q and D to a concentration map");
  fit->add_option("--config", fo->config, config_help);
  keyed(fit, fk, "--map", fo->map,
        "Concentration map CSV: the solver's (t, y, phi_l) or, with --species, an analyze --window "
        "map (t, bin_center, phi_<species>, f_mix, sigma_k_yy)");
  keyed(fit, fk, "--species", fo->species,
        "Species whose phi_<species> the analyze map holds (the large one); without --profile or "
        "--sigma-k-exp, rho and sigma_k_yy are the map's time averages");
  add_profile_options(fit, fk, fo->prof);
  keyed(fit, fk, "--width", fo->width, "Cell width W, m (default: from the map's cell centres)", "m");
  keyed(fit, fk, "--q0", fo->q0, "Starting q, s", "s");
  keyed(fit, fk, "--D0", fo->d0, "Starting D, m^2/s", "m^2/s");
  keyed_flag(fit, fk, "--fit-B", fo->fit_b, "Also fit the exponent B of --sigma-k-exp");
  add_start_options(fit, fk, fo->start);
  keyed(fit, fk, "--residuals", fo->residuals, "Write the residual map CSV");
  add_bootstrap_options(fit, fk, fo->boot,
                        "Moving-block bootstrap replicates over time for the errors (default 50; 0: off)",
                        "Bootstrap block length in frames (default 0: automatic from the residuals' lag-1 "
                        "autocorrelation)",
                        "Seed of the bootstrap's block draws (default 1)");
  auto fit_json = std::make_shared<std::string>();
  fit->add_option("--json", *fit_json, "Write the fit's JSON to this file instead of stdout");
  fit->callback([fo, fit_json, &action] {
    action = [fo, fit_json] {
      fo->keys.apply(fo->config);
      return fo->keys.run([&] {
        print_fit(dc::fit_command(*fo), *fit_json);
        return 0;
      });
    };
  });

  auto o2 = std::make_shared<Solve2dCommandOptions>();
  CLI::App* s2 = top->add_subcommand("solve2d", "Solve the combined 2-D model (TOML configuration)");
  s2->add_option("--config", o2->config, "TOML file: [grid] [model] [gravity] [fields] [time] [output]")->required();
  s2->add_option("--out", o2->overrides.out, "Output CSV (t, x, z, phi_l, phi_s); overrides output.file");
  s2->add_option("--mobility", o2->overrides.mobility,
                 "none or shear: D and s_g scaled by gamma_dot/gamma_dot_max of the [fields] grid's "
                 "time-averaged u_theta (r-z) or u_mix (y-z), as fit2d --mobility; overrides "
                 "fields.mobility");
  s2->callback([o2, &action] {
    action = [o2] {
      dc::solve2d_command(dc::load_solve2d_config(o2->config, o2->overrides), std::cout);
      return 0;
    };
  });

  auto f2 = std::make_shared<dc::Fit2dArgs>();
  dc::OptionFile& f2k = f2->keys;
  CLI::App* fit2d =
      top->add_subcommand("fit2d", "Least-squares fit of q, D (and s_g) of the 2-D model to an analyze grid map");
  fit2d->add_option("--config", f2->config, config_help);
  keyed(fit2d, f2k, "--map", f2->map,
        "analyze --grid r,z|y,z --window map CSV (t, <x>_lo/_hi/_center, z_lo/_hi/_center, "
        "phi_<species>, f_mix, the sigma column, u_r or v_mix, w_mix)");
  keyed(fit2d, f2k, "--species", f2->species, "Species whose phi_<species> is fitted (the large one)");
  keyed(fit2d, f2k, "--sigma", f2->sigma, "Column taken as sigma^k (default sigma_k_yy)");
  keyed(fit2d, f2k, "--flow", f2->flow,
        "Mean flow: projected (default: the map's time-averaged flow made divergence-free), raw, "
        "none",
        "", {"projected", "raw", "none"});
  keyed(fit2d, f2k, "--mobility", f2->mobility,
        "none (default) or shear: D and s_g scaled by gamma_dot/gamma_dot_max of the map's "
        "time-averaged u_theta (r-z) or u_mix (y-z)",
        "", {"none", "shear"});
  keyed(fit2d, f2k, "--rho-material", f2->rho_material, "Material density for f_mix, kg/m^3 (2520)", "kg/m^3");
  keyed(fit2d, f2k, "--q0", f2->q0, "Starting q, s", "s");
  keyed(fit2d, f2k, "--D0", f2->d0, "Starting D, m^2/s", "m^2/s");
  keyed(fit2d, f2k, "--s0", f2->s0,
        "Gravity segregation speed s_g = g cos(zeta)/c_D, m/s: the start with --fit-gravity, "
        "else fixed (default 0)",
        "m/s");
  keyed_flag(fit2d, f2k, "--fit-gravity", f2->fit_gravity, "Also fit s_g");
  add_start_options(fit2d, f2k, f2->start);
  keyed(fit2d, f2k, "--residuals", f2->residuals,
        "Write the residual map CSV (t, x, z, phi_l_data, phi_l_model, residual)");
  add_bootstrap_options(fit2d, f2k, f2->boot, "Moving-block bootstrap replicates over time (default 50; 0: off)",
                        "Bootstrap block length in frames (default 0: automatic)", "Seed of the bootstrap (default 1)");
  auto fit2d_json = std::make_shared<std::string>();
  fit2d->add_option("--json", *fit2d_json, "Write the fit's JSON to this file instead of stdout");
  fit2d->callback([f2, fit2d_json, &action] {
    action = [f2, fit2d_json] {
      f2->keys.apply(f2->config);
      return f2->keys.run([&] {
        print_fit(dc::fit2d_command(*f2), *fit2d_json);
        return 0;
      });
    };
  });
}

}  // namespace demix::app
