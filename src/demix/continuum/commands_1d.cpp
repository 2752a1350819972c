#include "demix/continuum/commands_1d.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "demix/continuum/fit.hpp"
#include "demix/continuum/fit_json.hpp"
#include "demix/continuum/model1d.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace demix::continuum {

namespace {

/// The steady no-flux profile of `model` with mean φ0: CSV y, phi_l, phi_s.
std::string steady_command(const SolveArgs& a, const Model1D& model) {
  const std::vector<double> phi = model.steady_state(a.phi0 * a.width);
  std::ostringstream csv;
  csv << "y,phi_l,phi_s\n";
  for (std::size_t j = 0; j < phi.size(); ++j)
    csv << format17(model.centres()[j]) << ',' << format17(phi[j]) << ',' << format17(1.0 - phi[j]) << '\n';
  write_file_atomically(a.out, csv.str());
  return fmt::format("steady state: {} cells, segregation index {:.6g}\n", phi.size(), segregation_index(phi));
}

/// The output times 0, t_out, 2 t_out, …, t_end (t_end always the last).
std::vector<double> output_times(double t_end, double t_out) {
  std::vector<double> times{0.0};
  const auto frames = static_cast<long>(std::floor(t_end / t_out * (1.0 + 1e-12)));
  if (frames > 1000000)
    throw InputError(fmt::format("--t-out {}: gives {} frames; at most 1e6 allowed", t_out, frames));
  for (long k = 1; k <= frames; ++k) times.push_back(std::min(t_end, static_cast<double>(k) * t_out));
  if (times.back() < t_end * (1.0 - 1e-12)) times.push_back(t_end);
  return times;
}

/// The segregation index CSV: t, sigma_bar, mass.
std::string index_csv(const Model1D& model, const Solution1D& s) {
  std::ostringstream idx;
  idx << "t,sigma_bar,mass\n";
  for (std::size_t k = 0; k < s.times.size(); ++k)
    idx << format17(s.times[k]) << ',' << format17(segregation_index(s.phi[k])) << ','
        << format17(total_mass(model.system(), s.phi[k])) << '\n';
  return idx.str();
}

}  // namespace

std::string solve_command(const SolveArgs& a) {
  a.keys.require("--width", "the cell width W, m");
  a.keys.require("--cells", "the number of cells");
  a.keys.require("--q", "the segregation coefficient q, s");
  a.keys.require("--D", "the diffusivity D, m^2/s");
  if (a.out.empty()) throw InputError("--out FILE is required");
  if (!(a.phi0 >= 0.0 && a.phi0 <= 1.0)) throw InputError(fmt::format("--phi0 {}: allowed 0 <= phi0 <= 1", a.phi0));
  Model1DParams p;
  p.width = a.width;
  p.cells = a.cells;
  p.q = a.q;
  p.diffusivity = a.d;
  p.drift = a.drift;
  const Model1D model(p, a.prof.make());
  if (a.steady) return steady_command(a, model);
  if (a.t_end == -1.0) throw InputError("--t-end is required (end time > 0, s) unless --steady is given");
  if (!(a.t_end > 0.0) || !std::isfinite(a.t_end))
    throw InputError(fmt::format("--t-end {}: the end time must be > 0 (s)", a.t_end));
  const double t_out = a.t_out > 0.0 ? a.t_out : a.t_end / 100.0;
  if (a.t_out < 0.0) throw InputError(fmt::format("--t-out {}: must be > 0 (s)", a.t_out));
  const std::vector<double> times = output_times(a.t_end, t_out);
  IntegratorOptions opt;
  opt.scheme = parse_scheme(a.scheme);
  opt.dt_max = a.dt > 0.0 ? a.dt : t_out / 10.0;
  if (a.dt < 0.0) throw InputError(fmt::format("--dt {}: must be > 0 (s)", a.dt));
  const Solution1D s = solve(model, std::vector<double>(model.centres().size(), a.phi0), times, opt);
  ConcentrationMap m;
  m.times = s.times;
  m.y = model.centres();
  m.phi = s.phi;
  write_file_atomically(a.out, map_csv(m));
  if (!a.index.empty()) write_file_atomically(a.index, index_csv(model, s));
  const double m0 = total_mass(model.system(), s.phi.front()), m1 = total_mass(model.system(), s.phi.back());
  return fmt::format("{} frames to t = {} s; segregation index {:.6g} -> {:.6g}; relative mass change {:.3g}\n",
                     s.times.size(), a.t_end, segregation_index(s.phi.front()), segregation_index(s.phi.back()),
                     (m1 - m0) / m0);
}

nlohmann::json fit_command(const FitArgs& a) {
  a.keys.require("--map", "the concentration map CSV");
  a.keys.require("--q0", "the starting q, s");
  a.keys.require("--D0", "the starting D, m^2/s");
  const MapColumns columns = a.species.empty() ? MapColumns{} : MapColumns::analyze(a.species);
  const ConcentrationMap map = read_map(a.map, columns);
  FitSetup s;
  // ρ(y), σ^k_yy(y): --sigma-k-exp or --profile, else the time averages of an analyze map.
  std::string profile_source = a.prof.profile.empty() ? "sigma_k_exp" : "profile";
  if (!a.prof.given() && !a.species.empty()) {
    s.profile = profile_from_map(a.map, columns, a.prof.rho_material);
    profile_source = "map";
  } else {
    s.profile = a.prof.make();
  }
  s.width = a.width;
  s.phi0 = a.start.phi0;
  s.q0 = a.q0;
  s.d0 = a.d0;
  s.fit_b = a.fit_b;
  a.start.check();
  s.from_first_frame = a.start.first_frame;
  a.start.check_dt();
  s.integrator.dt_max = a.start.dt;
  s.bootstrap = a.boot.options();
  const FitResult r = fit_map(map, s);
  nlohmann::json out;
  add_fit_json(out, r, a.start.first_frame, "continuum fit");
  out["width"] = r.width;
  out["cells"] = map.y.size();
  out["frames"] = map.times.size();
  out["map_columns"] = {columns.time, columns.position, columns.phi};
  out["profile_source"] = profile_source;
  add_bootstrap_json(out, r.names, r.bootstrap, s.bootstrap);
  if (!a.residuals.empty()) {
    write_file_atomically(a.residuals, residual_csv(map, r.model));
    out["residuals_file"] = a.residuals;
  }
  return out;
}

}  // namespace demix::continuum
