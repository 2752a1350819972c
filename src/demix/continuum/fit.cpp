#include "demix/continuum/fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "demix/continuum/fit_common.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace demix::continuum {

namespace {

using fit_common::distinct;

std::size_t index_of(const std::vector<double>& sorted, double x) {
  return static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), x) - sorted.begin());
}

/// Width of the uniform grid whose cell centres are `y` (symmetric about 0); checks the grid.
double grid_width(const std::vector<double>& y, double width, const std::string& what) {
  const std::size_t n = y.size();
  if (n < 2) throw InputError(fmt::format("{}: need at least 2 distinct y values, got {}", what, n));
  const double h = (y.back() - y.front()) / static_cast<double>(n - 1);
  for (std::size_t j = 1; j < n; ++j)
    if (std::abs(y[j] - y[j - 1] - h) > 1e-6 * h)
      throw InputError(
          fmt::format("{}: y values are not uniformly spaced (y = {} after {}, spacing {})", what, y[j], y[j - 1], h));
  if (std::abs(y.front() + y.back()) > 1e-6 * h)
    throw InputError(
        fmt::format("{}: cell centres from {} to {} are not symmetric about y = 0", what, y.front(), y.back()));
  const double w = h * static_cast<double>(n);
  if (width > 0.0 && std::abs(width - w) > 1e-6 * w)
    throw InputError(fmt::format("--width {}: the map's {} cell centres imply W = {}", width, n, w));
  return w;
}

struct Residuals {
  const ConcentrationMap* map;
  const FitSetup* setup;
  double width;
  std::vector<double> initial;  // φ^l at t_start
  double t_start;
  std::size_t first;  // first frame in the residual
  mutable int evaluations = 0;

  int inputs() const { return setup->fit_b ? 3 : 2; }
  int values() const { return fit_common::defined_in(map->phi, first); }

  /// x = (q/q_s, ln D[, B/B_s]) with scales from the starting values.
  void unpack(const Eigen::VectorXd& x, double& q, double& d, double& b) const {
    q = x[0] * q_scale();
    d = std::exp(x[1]);
    b = setup->fit_b ? x[2] * b_scale() : setup->profile.b();
  }
  double q_scale() const { return setup->q0 != 0.0 ? std::abs(setup->q0) : 1.0; }
  double b_scale() const { return setup->profile.b() != 0.0 ? std::abs(setup->profile.b()) : 1.0; }

  StressProfile profile_for(double b) const {
    if (!setup->fit_b) return setup->profile;
    return StressProfile::exponential(setup->profile.a(), b, setup->profile.rho_constant());
  }

  void residual(double q, double d, double b, Eigen::VectorXd& f) const {
    ++evaluations;
    const ConcentrationMap m = model_map(*map, profile_for(b), width, initial, t_start, q, d, setup->integrator);
    Eigen::Index i = 0;
    for (std::size_t k = first; k < map->times.size(); ++k)
      for (std::size_t j = 0; j < map->y.size(); ++j)
        if (!std::isnan(map->phi[k][j])) f[i++] = m.phi[k][j] - map->phi[k][j];
  }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    double q = 0, d = 0, b = 0;
    unpack(x, q, d, b);
    if (!(d > 0.0) || !std::isfinite(d) || !std::isfinite(q)) return -1;
    return fit_common::guarded([&] { residual(q, d, b, f); });
  }
};

}  // namespace

MapColumns MapColumns::analyze(const std::string& species) {
  if (species.empty()) throw InputError("--species: the species name must not be empty");
  MapColumns c;
  c.time = "t";
  c.position = "bin_center";
  c.phi = "phi_" + species;
  return c;
}

ConcentrationMap read_map(const std::string& path, const MapColumns& columns) {
  const CsvTable t = CsvTable::read(path);
  auto species = [&t] {
    std::string present;
    for (const std::string& name : t.names())
      if (name.rfind("phi_", 0) == 0) present += (present.empty() ? "" : ", ") + name.substr(4);
    return present.empty() ? std::string("none") : present;
  };
  if (!t.has(columns.position) && columns.position == "y" && t.has("bin_center"))
    throw InputError(
        fmt::format("map '{}' is an analyze map (bin_center, phi_<species>): give --species NAME (species in "
                    "the map: {})",
                    path, species()));
  if (!t.has(columns.phi) && t.has(columns.position))
    throw InputError(fmt::format("map '{}' has no column '{}'; species in the map: {}", path, columns.phi, species()));
  const std::vector<double>& tc = t.column(columns.time);
  const std::vector<double>& yc = t.column(columns.position);
  const std::vector<double>& pc = t.column(columns.phi);
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (!std::isfinite(tc[r]) || !std::isfinite(yc[r]))
      throw InputError(fmt::format("{}:{}: {} = {}, {} = {}; both must be finite numbers", path, t.line_of(r),
                                   columns.time, tc[r], columns.position, yc[r]));
  ConcentrationMap m;
  m.times = distinct(tc);
  m.y = distinct(yc);
  if (m.times.empty()) throw InputError(fmt::format("map '{}' has no data rows", path));
  if (t.rows() != m.times.size() * m.y.size())
    throw InputError(fmt::format("map '{}': {} rows, but {} distinct times × {} distinct {} need {}", path, t.rows(),
                                 m.times.size(), m.y.size(), columns.position, m.times.size() * m.y.size()));
  m.phi.assign(m.times.size(), std::vector<double>(m.y.size(), std::numeric_limits<double>::quiet_NaN()));
  std::vector<std::vector<char>> seen(m.times.size(), std::vector<char>(m.y.size(), 0));
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (!std::isnan(pc[r]) && !(pc[r] >= 0.0 && pc[r] <= 1.0))
      throw InputError(fmt::format("{}:{}: {} = {}; allowed: 0 <= {} <= 1, or nan (no data)", path, t.line_of(r),
                                   columns.phi, pc[r], columns.phi));
    const std::size_t k = index_of(m.times, tc[r]), j = index_of(m.y, yc[r]);
    if (seen[k][j] != 0)
      throw InputError(fmt::format("{}:{}: ({} = {}, {} = {}) appears twice", path, t.line_of(r), columns.time, tc[r],
                                   columns.position, yc[r]));
    seen[k][j] = 1;
    m.phi[k][j] = pc[r];
  }
  if (m.times.front() < 0.0) throw InputError(fmt::format("map '{}': time {} < 0", path, m.times.front()));
  return m;
}

StressProfile profile_from_map(const std::string& path, const MapColumns& columns, double rho_material) {
  if (!(rho_material > 0.0) || !std::isfinite(rho_material))
    throw InputError(fmt::format("--rho-material {}: must be > 0 (kg/m^3)", rho_material));
  const CsvTable t = CsvTable::read(path);
  const std::vector<double>& yc = t.column(columns.position);
  const std::vector<double>& fc = t.column("f_mix");
  const std::vector<double>& sc = t.column("sigma_k_yy");
  const std::vector<double> y = distinct(yc);
  std::vector<double> f_sum(y.size(), 0.0), s_sum(y.size(), 0.0);
  std::vector<int> f_n(y.size(), 0), s_n(y.size(), 0);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    // A window in which the bin holds no particles (f_mix = 0) contributes 0 to both means (its
    // sigma_k_yy, nan or 0, counts as 0): the time means of ρ and σ^k are those of the momentum
    // balance. Other nan cells are skipped.
    const std::size_t j = index_of(y, yc[r]);
    if (!std::isfinite(fc[r])) continue;
    f_sum[j] += fc[r];
    ++f_n[j];
    if (fc[r] == 0.0) {
      ++s_n[j];
    } else if (std::isfinite(sc[r])) {
      s_sum[j] += sc[r];
      ++s_n[j];
    }
  }
  std::vector<double> sigma(y.size()), rho(y.size());
  for (std::size_t j = 0; j < y.size(); ++j) {
    const double f = f_n[j] > 0 ? f_sum[j] / f_n[j] : 0.0;
    if (!(f > 0.0) || s_n[j] == 0)
      throw InputError(
          fmt::format("map '{}': the bin at {} = {} holds no particles in any window (f_mix = {}, {} windows "
                      "with sigma_k_yy); bin only the flowing region (analyze --range)",
                      path, columns.position, y[j], f, s_n[j]));
    rho[j] = rho_material * f;
    sigma[j] = s_sum[j] / s_n[j];
  }
  return StressProfile::table(y, sigma, rho, path);
}

int defined_cells(const ConcentrationMap& map) {
  int n = 0;
  for (const auto& row : map.phi)
    for (const double v : row) n += std::isnan(v) ? 0 : 1;
  return n;
}

std::string map_csv(const ConcentrationMap& map) {
  std::ostringstream out;
  out << "t,y,phi_l,phi_s\n";
  for (std::size_t k = 0; k < map.times.size(); ++k)
    for (std::size_t j = 0; j < map.y.size(); ++j)
      out << format17(map.times[k]) << ',' << format17(map.y[j]) << ',' << format17(map.phi[k][j]) << ','
          << format17(1.0 - map.phi[k][j]) << '\n';
  return out.str();
}

std::string residual_csv(const ConcentrationMap& data, const ConcentrationMap& model) {
  std::ostringstream out;
  out << "t,y,phi_l_data,phi_l_model,residual\n";
  for (std::size_t k = 0; k < data.times.size(); ++k)
    for (std::size_t j = 0; j < data.y.size(); ++j)
      out << format17(data.times[k]) << ',' << format17(data.y[j]) << ',' << format17(data.phi[k][j]) << ','
          << format17(model.phi[k][j]) << ',' << format17(data.phi[k][j] - model.phi[k][j]) << '\n';
  return out.str();
}

ConcentrationMap model_map(const ConcentrationMap& grid, const StressProfile& profile, double width, double phi0,
                           double q, double d, const IntegratorOptions& opt) {
  return model_map(grid, profile, width, std::vector<double>(grid.y.size(), phi0), 0.0, q, d, opt);
}

ConcentrationMap model_map(const ConcentrationMap& grid, const StressProfile& profile, double width,
                           const std::vector<double>& initial, double t_start, double q, double d,
                           const IntegratorOptions& opt) {
  Model1DParams p;
  p.width = width;
  p.cells = static_cast<int>(grid.y.size());
  p.q = q;
  p.diffusivity = d;
  const Model1D model(p, profile);
  std::vector<double> times = grid.times;
  for (double& t : times) t = std::max(0.0, t - t_start);
  const Solution1D s = solve(model, initial, times, opt);
  ConcentrationMap out;
  out.times = grid.times;
  out.y = model.centres();
  out.phi = s.phi;
  return out;
}

FitResult fit_map(const ConcentrationMap& map, const FitSetup& setup) {
  if (!(setup.d0 > 0.0)) throw InputError(fmt::format("--D0 {}: the starting D must be > 0 (m^2/s)", setup.d0));
  if (setup.fit_b && !setup.profile.analytic())
    throw InputError("--fit-B needs the analytic profile --sigma-k-exp A B, not a profile table");
  FitResult r;
  r.width = grid_width(map.y, setup.width, "fit map");
  const fit_common::Start start =
      fit_common::model_start(map.times, map.phi, map.y.size(), setup.from_first_frame, setup.phi0, "fit map",
                              "fit map: the first frame has no data (every cell nan)");
  r.phi0 = start.phi0;
  const std::vector<double>& initial = start.initial;
  const double t_start = start.t_start;
  IntegratorOptions opt = setup.integrator;
  if (!(opt.dt_max > 0.0)) opt.dt_max = fit_common::default_dt_max(map.times, t_start);
  FitSetup s = setup;
  s.integrator = opt;
  Residuals f{&map, &s, r.width, initial, t_start, setup.from_first_frame ? 1U : 0U};
  const int p = f.inputs();
  const int m = f.values();
  if (m <= p) throw InputError(fmt::format("fit map: {} points cannot determine {} parameters", m, p));
  Eigen::VectorXd x(p);
  x[0] = setup.q0 / f.q_scale();
  x[1] = std::log(setup.d0);
  if (setup.fit_b) x[2] = setup.profile.b() / f.b_scale();
  const fit_common::Minimum min = fit_common::minimize(f, x);
  double q = 0, d = 0, b = 0;
  f.unpack(x, q, d, b);
  r.names = {"q", "D"};
  r.raw_values = {q, d};
  if (setup.fit_b) {
    r.names.emplace_back("B");
    r.raw_values.push_back(b);
  }
  // Jacobian in the physical parameters (q, D[, B]) at the optimum, by central differences.
  Eigen::VectorXd f0(m);
  f.residual(q, d, b, f0);
  const Eigen::MatrixXd jac = fit_common::physical_jacobian(
      r.raw_values, m,
      [&](const std::vector<double>& v, Eigen::VectorXd& out) { f.residual(v[0], v[1], setup.fit_b ? v[2] : b, out); },
      [](int) { return 1e-300; });
  r.fitted_frames = static_cast<int>(map.times.size() - f.first);
  r.missing = r.fitted_frames * static_cast<int>(map.y.size()) - m;
  const fit::Covariance cov = fit_common::set_statistics(r, f0, jac);
  const double cell = r.width / static_cast<double>(map.y.size());
  fit_common::conclude(r, min, cov, cell, r.width, map.times.back() - t_start);
  r.evaluations = f.evaluations;
  r.model = model_map(map, f.profile_for(b), r.width, initial, t_start, q, d, opt);
  r.residual = map;
  for (std::size_t k = 0; k < map.times.size(); ++k)
    for (std::size_t j = 0; j < map.y.size(); ++j)
      r.residual.phi[k][j] = k < f.first ? fit_common::kNaN : map.phi[k][j] - r.model.phi[k][j];
  r.residual_autocorrelation = lag1_autocorrelation(r.residual.phi);
  r.std_error_inflation = fit_common::std_error_inflation(r.residual_autocorrelation);
  // Moving-block bootstrap over the fitted frames: best-fit model plus resampled residual rows,
  // refitted from the best-fit values (bootstrap.hpp).
  FitSetup again = s;
  again.bootstrap.replicates = 0;
  BootstrapOptions boot = setup.bootstrap;
  if (!r.converged) boot.replicates = 0;  // no spread of a non-result
  again.q0 = q;
  again.d0 = d;
  if (setup.fit_b) again.profile = StressProfile::exponential(setup.profile.a(), b, setup.profile.rho_constant());
  r.bootstrap = fit_common::refit_bootstrap(map, r.model.phi, r.residual.phi, f.first, boot,
                                            [&](const ConcentrationMap& rep) { return fit_map(rep, again); });
  return r;
}

}  // namespace demix::continuum
