// `demix continuum`: the continuum segregation models of SPEC §4 — `solve` (1-D kinetic-stress
// model [7.1]-[7.3]), `fit` (least-squares q, D to a concentration map) and `solve2d` (the combined
// 2-D model with [6.22] gravity segregation, configured by TOML).
#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "demix/continuum/csv.hpp"
#include "demix/continuum/fit.hpp"
#include "demix/continuum/model1d.hpp"
#include "demix/continuum/model2d.hpp"
#include "demix/core/error.hpp"

namespace demix::app {

namespace {

namespace dc = demix::continuum;

struct ProfileOptions {
  std::vector<double> sigma_exp;  // A B
  std::string profile;            // analyze CSV
  double rho = 0.0, rho_material = 2520.0;

  dc::StressProfile make() const {
    if (!profile.empty() && !sigma_exp.empty())
      throw InputError("give either --sigma-k-exp A B or --profile FILE, not both");
    if (!profile.empty()) return dc::StressProfile::read_csv(profile, rho_material);
    if (sigma_exp.size() != 2)
      throw InputError(
          "the kinetic stress is required: --sigma-k-exp A B (Pa, 1/m) or --profile FILE");
    if (!(rho > 0.0))
      throw InputError(fmt::format("--rho {}: the density must be > 0 (kg/m^3)", rho));
    return dc::StressProfile::exponential(sigma_exp[0], sigma_exp[1], rho);
  }
  void add(CLI::App* cmd) {
    cmd->add_option("--sigma-k-exp", sigma_exp,
                    "Analytic kinetic stress sigma^k_yy = A exp(B|y|): A (Pa) B (1/m)")
        ->expected(2);
    cmd->add_option("--rho", rho, "Constant bulk density for --sigma-k-exp, kg/m^3");
    cmd->add_option("--profile", profile,
                    "Profile CSV (columns bin_center, sigma_k_yy, rho or f_mix)");
    cmd->add_option("--rho-material", rho_material,
                    "Material density for f_mix, kg/m^3 (default 2520)");
  }
};

dc::TimeScheme parse_scheme(const std::string& s) {
  if (s == "bdf2") return dc::TimeScheme::bdf2;
  if (s == "euler") return dc::TimeScheme::backward_euler;
  throw InputError(fmt::format("--scheme '{}' is unknown; allowed: bdf2, euler", s));
}

struct SolveOptions {
  ProfileOptions prof;
  double width = 0, q = 0, d = 0, drift = 0, t_end = -1, t_out = 0, dt = 0, phi0 = 0.5;
  int cells = 0;
  bool steady = false;
  std::string out, index, scheme = "bdf2";
};

int run_solve(const SolveOptions& o) {
  if (o.out.empty()) throw InputError("--out FILE is required");
  if (!(o.phi0 >= 0.0 && o.phi0 <= 1.0))
    throw InputError(fmt::format("--phi0 {}: allowed 0 <= phi0 <= 1", o.phi0));
  dc::Model1DParams p;
  p.width = o.width;
  p.cells = o.cells;
  p.q = o.q;
  p.diffusivity = o.d;
  p.drift = o.drift;
  const dc::Model1D model(p, o.prof.make());
  std::ostringstream csv;
  if (o.steady) {
    const std::vector<double> phi = model.steady_state(o.phi0 * o.width);
    csv << "y,phi_l,phi_s\n";
    for (std::size_t j = 0; j < phi.size(); ++j)
      csv << dc::format17(model.centres()[j]) << ',' << dc::format17(phi[j]) << ','
          << dc::format17(1.0 - phi[j]) << '\n';
    dc::write_file_atomically(o.out, csv.str());
    std::cout << fmt::format("steady state: {} cells, segregation index {:.6g}\n", phi.size(),
                             dc::segregation_index(phi));
    return 0;
  }
  if (o.t_end == -1.0)
    throw InputError("--t-end is required (end time > 0, s) unless --steady is given");
  if (!(o.t_end > 0.0) || !std::isfinite(o.t_end))
    throw InputError(fmt::format("--t-end {}: the end time must be > 0 (s)", o.t_end));
  const double t_out = o.t_out > 0.0 ? o.t_out : o.t_end / 100.0;
  if (o.t_out < 0.0) throw InputError(fmt::format("--t-out {}: must be > 0 (s)", o.t_out));
  std::vector<double> times{0.0};
  const auto frames = static_cast<long>(std::floor(o.t_end / t_out * (1.0 + 1e-12)));
  if (frames > 1000000)
    throw InputError(
        fmt::format("--t-out {}: gives {} frames; at most 1e6 allowed", t_out, frames));
  for (long k = 1; k <= frames; ++k)
    times.push_back(std::min(o.t_end, static_cast<double>(k) * t_out));
  if (times.back() < o.t_end * (1.0 - 1e-12)) times.push_back(o.t_end);
  dc::IntegratorOptions opt;
  opt.scheme = parse_scheme(o.scheme);
  opt.dt_max = o.dt > 0.0 ? o.dt : t_out / 10.0;
  if (o.dt < 0.0) throw InputError(fmt::format("--dt {}: must be > 0 (s)", o.dt));
  const dc::Solution1D s =
      dc::solve(model, std::vector<double>(model.centres().size(), o.phi0), times, opt);
  dc::ConcentrationMap m;
  m.times = s.times;
  m.y = model.centres();
  m.phi = s.phi;
  dc::write_file_atomically(o.out, dc::map_csv(m));
  if (!o.index.empty()) {
    std::ostringstream idx;
    idx << "t,sigma_bar,mass\n";
    for (std::size_t k = 0; k < s.times.size(); ++k)
      idx << dc::format17(s.times[k]) << ',' << dc::format17(dc::segregation_index(s.phi[k])) << ','
          << dc::format17(dc::total_mass(model.system(), s.phi[k])) << '\n';
    dc::write_file_atomically(o.index, idx.str());
  }
  const double m0 = dc::total_mass(model.system(), s.phi.front()),
               m1 = dc::total_mass(model.system(), s.phi.back());
  std::cout << fmt::format(
      "{} frames to t = {} s; segregation index {:.6g} -> {:.6g}; relative mass change {:.3g}\n",
      s.times.size(), o.t_end, dc::segregation_index(s.phi.front()),
      dc::segregation_index(s.phi.back()), (m1 - m0) / m0);
  return 0;
}

struct FitOptions {
  ProfileOptions prof;
  std::string map, residuals;
  double width = 0, q0 = 0, d0 = 0, phi0 = -1, dt = 0, b0 = 0;
  bool fit_b = false;
};

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

int run_fit(const FitOptions& o) {
  const dc::ConcentrationMap map = dc::read_map(o.map);
  dc::FitSetup s;
  s.profile = o.prof.make();
  s.width = o.width;
  s.phi0 = o.phi0;
  s.q0 = o.q0;
  s.d0 = o.d0;
  s.fit_b = o.fit_b;
  if (o.dt < 0.0) throw InputError(fmt::format("--dt {}: must be > 0 (s)", o.dt));
  s.integrator.dt_max = o.dt;
  const dc::FitResult r = dc::fit_map(map, s);
  nlohmann::json out;
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    out[r.names[i]] = r.values[i];
    out[r.names[i] + "_std_error"] = finite_or_null(r.std_errors[i]);
  }
  nlohmann::json cov = nlohmann::json::array();
  for (const auto& row : r.covariance) {
    nlohmann::json jr = nlohmann::json::array();
    for (const double v : row) jr.push_back(finite_or_null(v));
    cov.push_back(jr);
  }
  out["parameters"] = r.names;
  out["covariance"] = cov;
  out["rss"] = r.rss;
  out["residual_std"] = r.residual_std;
  out["points"] = r.points;
  out["dof"] = r.dof;
  out["converged"] = r.converged;
  out["model_evaluations"] = r.evaluations;
  out["phi0"] = r.phi0;
  out["width"] = r.width;
  out["cells"] = map.y.size();
  out["frames"] = map.times.size();
  if (!o.residuals.empty()) {
    dc::write_file_atomically(o.residuals, dc::residual_csv(map, r.model));
    out["residuals_file"] = o.residuals;
  }
  std::cout << out.dump(2) << '\n';
  return 0;
}

// ---- solve2d: TOML configuration -------------------------------------------------------------

template <typename T>
T need(const toml::table& t, const std::string& file, const std::string& key) {
  const auto node = t.at_path(key);
  if (!node) throw InputError(fmt::format("{}: missing key '{}'", file, key));
  if constexpr (std::is_same_v<T, double>) {
    if (const auto v = node.value<double>()) return *v;
  } else if constexpr (std::is_same_v<T, int>) {
    if (const auto v = node.value<int64_t>()) return static_cast<int>(*v);
  } else {
    if (const auto v = node.value<std::string>()) return *v;
  }
  const char* want = std::is_same_v<T, double> ? "a number"
                     : std::is_same_v<T, int>  ? "an integer"
                                               : "a string";
  throw InputError(fmt::format("{}: key '{}' must be {}", file, key, want));
}

template <typename T>
T get(const toml::table& t, const std::string& file, const std::string& key, T fallback) {
  return t.at_path(key) ? need<T>(t, file, key) : fallback;
}

std::pair<double, double> need_range(const toml::table& t, const std::string& file,
                                     const std::string& key) {
  const toml::array* a = t.at_path(key).as_array();
  if (a == nullptr || a->size() != 2 || !(*a)[0].value<double>() || !(*a)[1].value<double>())
    throw InputError(
        fmt::format("{}: key '{}' must be an array of two numbers [min, max]", file, key));
  return {*(*a)[0].value<double>(), *(*a)[1].value<double>()};
}

struct Solve2dOptions {
  std::string config, out;
};

int run_solve2d(const Solve2dOptions& o) {
  toml::table t;
  try {
    t = toml::parse_file(o.config);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << o.config << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(msg.str());
  }
  const std::string& f = o.config;
  dc::Grid2D g;
  const std::string geom = get<std::string>(t, f, "grid.geometry", "planar");
  if (geom == "planar") {
    g.geometry = dc::Geometry::planar;
  } else if (geom == "axisymmetric") {
    g.geometry = dc::Geometry::axisymmetric;
  } else {
    throw InputError(fmt::format(
        "{}: grid.geometry = '{}'; allowed: planar (y-z), axisymmetric (r-z)", f, geom));
  }
  std::tie(g.x_min, g.x_max) = need_range(t, f, "grid.x");
  std::tie(g.z_min, g.z_max) = need_range(t, f, "grid.z");
  g.nx = need<int>(t, f, "grid.nx");
  g.nz = need<int>(t, f, "grid.nz");
  dc::Model2DParams p;
  p.q = get<double>(t, f, "model.q", 0.0);
  p.diffusivity = need<double>(t, f, "model.D");
  if (t.at_path("gravity")) {
    const double deg = get<double>(t, f, "gravity.incline_deg", 0.0);
    p.gravity_speed =
        dc::gray_thornton_speed(get<double>(t, f, "gravity.g", 9.81),
                                deg * std::numbers::pi / 180.0, need<double>(t, f, "gravity.c_D"));
  }
  dc::Fields2D fields;
  const double rho_material = get<double>(t, f, "fields.rho_material", 2520.0);
  if (t.at_path("fields.file")) {
    fields = dc::read_fields_csv(need<std::string>(t, f, "fields.file"), g, rho_material);
  } else {
    // Analytic: σ^k = A exp(B |x − x_c|) (x_c the centre of the x range), constant ρ, no flow.
    const toml::array* a = t.at_path("fields.sigma_k_exp").as_array();
    if (a == nullptr || a->size() != 2 || !(*a)[0].value<double>() || !(*a)[1].value<double>())
      throw InputError(fmt::format("{}: give fields.file or fields.sigma_k_exp = [A, B]", f));
    const double sa = *(*a)[0].value<double>(), sb = *(*a)[1].value<double>();
    const double rho = need<double>(t, f, "fields.rho");
    const double xc = 0.5 * (g.x_min + g.x_max), dx = (g.x_max - g.x_min) / g.nx;
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        fields.sigma_k.push_back(sa * std::exp(sb * std::abs(g.x_min + (i + 0.5) * dx - xc)));
        fields.rho.push_back(rho);
      }
  }
  const dc::Model2D model(g, fields, p);
  const double t_end = need<double>(t, f, "time.t_end");
  if (!(t_end > 0.0))
    throw InputError(fmt::format("{}: time.t_end = {}; must be > 0 (s)", f, t_end));
  const double t_out = get<double>(t, f, "time.t_out", t_end / 100.0);
  if (!(t_out > 0.0))
    throw InputError(fmt::format("{}: time.t_out = {}; must be > 0 (s)", f, t_out));
  dc::IntegratorOptions opt;
  opt.scheme = parse_scheme(get<std::string>(t, f, "time.scheme", "bdf2"));
  opt.dt_max = get<double>(t, f, "time.dt", t_out / 10.0);
  const double phi0 = get<double>(t, f, "model.phi0", 0.5);
  const std::string out = !o.out.empty() ? o.out : get<std::string>(t, f, "output.file", "");
  if (out.empty()) throw InputError("solve2d: give --out FILE or output.file in the configuration");
  dc::Integrator integ(model.system(), std::vector<double>(model.system().cells(), phi0), opt);
  std::ostringstream csv;
  csv << "t,x,z,phi_l,phi_s\n";
  auto frame = [&] {
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        const double v = integ.phi()[model.index(i, k)];
        csv << dc::format17(integ.time()) << ','
            << dc::format17(model.x_centres()[static_cast<std::size_t>(i)]) << ','
            << dc::format17(model.z_centres()[static_cast<std::size_t>(k)]) << ','
            << dc::format17(v) << ',' << dc::format17(1.0 - v) << '\n';
      }
  };
  const double m0 = dc::total_mass(model.system(), integ.phi());
  frame();
  const auto frames = static_cast<long>(std::floor(t_end / t_out * (1.0 + 1e-12)));
  for (long k = 1; k <= frames; ++k) {
    integ.advance_to(std::min(t_end, static_cast<double>(k) * t_out));
    frame();
  }
  if (integ.time() < t_end * (1.0 - 1e-12)) {
    integ.advance_to(t_end);
    frame();
  }
  dc::write_file_atomically(out, csv.str());
  std::cout << fmt::format("2-D {} x {} to t = {} s; relative mass change {:.3g}\n", g.nx, g.nz,
                           t_end, (dc::total_mass(model.system(), integ.phi()) - m0) / m0);
  return 0;
}

}  // namespace

void add_continuum_command(CLI::App& app, Action& action) {
  CLI::App* top = app.add_subcommand("continuum", "Continuum segregation models (SPEC section 4)");
  top->require_subcommand(1);

  auto so = std::make_shared<SolveOptions>();
  CLI::App* solve = top->add_subcommand("solve", "Solve the 1-D kinetic-stress model [7.1]-[7.3]");
  solve->add_option("--width", so->width, "Cell width W, m (domain -W/2..W/2)")->required();
  solve->add_option("--cells", so->cells, "Number of finite-volume cells")->required();
  so->prof.add(solve);
  solve->add_option("--q", so->q, "Segregation coefficient q = B/c_D, s")->required();
  solve->add_option("--D", so->d, "Diffusivity D = d/c_D, m^2/s")->required();
  solve->add_option("--drift", so->drift,
                    "Extra constant segregation speed toward +y, m/s (Gray-Thornton [6.22])");
  solve->add_option("--phi0", so->phi0, "Uniform initial phi_l (default 0.5 [7.2])");
  solve->add_option("--t-end", so->t_end, "End time, s");
  solve->add_option("--t-out", so->t_out, "Output interval, s (default t_end/100)");
  solve->add_option("--dt", so->dt, "Largest time step, s (default t_out/10)");
  solve->add_option("--scheme", so->scheme, "bdf2 (default) or euler");
  solve->add_flag("--steady", so->steady, "Compute the steady no-flux profile directly");
  solve->add_option("--out", so->out,
                    "Output CSV (t, y, phi_l, phi_s; with --steady: y, phi_l, phi_s)");
  solve->add_option("--index", so->index,
                    "Also write the segregation index CSV (t, sigma_bar, mass)");
  solve->callback([so, &action] { action = [so] { return run_solve(*so); }; });

  auto fo = std::make_shared<FitOptions>();
  CLI::App* fit = top->add_subcommand("fit", "Least-squares fit of q and D to a concentration map");
  fit->add_option("--map", fo->map, "Concentration map CSV (t, y, phi_l[, phi_s])")->required();
  fo->prof.add(fit);
  fit->add_option("--width", fo->width, "Cell width W, m (default: from the map's cell centres)");
  fit->add_option("--q0", fo->q0, "Starting q, s")->required();
  fit->add_option("--D0", fo->d0, "Starting D, m^2/s")->required();
  fit->add_flag("--fit-B", fo->fit_b, "Also fit the exponent B of --sigma-k-exp");
  fit->add_option("--phi0", fo->phi0, "Uniform initial phi_l (default: the map's mean)");
  fit->add_option("--dt", fo->dt, "Largest time step, s (default: 1/20 of the frame interval)");
  fit->add_option("--residuals", fo->residuals, "Write the residual map CSV");
  fit->callback([fo, &action] { action = [fo] { return run_fit(*fo); }; });

  auto o2 = std::make_shared<Solve2dOptions>();
  CLI::App* s2 =
      top->add_subcommand("solve2d", "Solve the combined 2-D model (TOML configuration)");
  s2->add_option("--config", o2->config,
                 "TOML file: [grid] [model] [gravity] [fields] [time] [output]")
      ->required();
  s2->add_option("--out", o2->out, "Output CSV (t, x, z, phi_l, phi_s); overrides output.file");
  s2->callback([o2, &action] { action = [o2] { return run_solve2d(*o2); }; });
}

}  // namespace demix::app
