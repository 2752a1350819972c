#include "demix/continuum/fit2d.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "demix/continuum/fit_common.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace demix::continuum {

namespace {

using fit_common::distinct;
using fit_common::kNaN;

/// Cell index of (x, z) in the grid, or −1 if it is not a cell centre.
long cell_of(const Grid2D& g, double x, double z) {
  const double dx = (g.x_max - g.x_min) / g.nx, dz = (g.z_max - g.z_min) / g.nz;
  const double fi = (x - g.x_min) / dx - 0.5, fk = (z - g.z_min) / dz - 0.5;
  const long i = std::lround(fi), k = std::lround(fk);
  if (i < 0 || i >= g.nx || k < 0 || k >= g.nz || std::abs(fi - static_cast<double>(i)) > 1e-6 ||
      std::abs(fk - static_cast<double>(k)) > 1e-6)
    return -1;
  return k * g.nx + i;
}

struct Residuals2D {
  const Map2D* map;
  const Fit2DSetup* setup;
  std::vector<double> initial;
  double t_start;
  std::size_t first;
  IntegratorOptions opt;
  mutable int evaluations = 0;

  int inputs() const { return setup->fit_gravity ? 3 : 2; }
  int values() const { return fit_common::defined_in(map->phi, first); }
  double q_scale() const { return setup->q0 != 0.0 ? std::abs(setup->q0) : 1.0; }
  double s_scale() const { return setup->s0 != 0.0 ? std::abs(setup->s0) : 1e-3; }
  Model2DParams unpack(const Eigen::VectorXd& x) const {
    Model2DParams p;
    p.q = x[0] * q_scale();
    p.diffusivity = std::exp(x[1]);
    p.gravity_speed = setup->fit_gravity ? x[2] * s_scale() : setup->s0;
    return p;
  }
  void residual(const Model2DParams& p, Eigen::VectorXd& f) const {
    ++evaluations;
    const Map2D m = model_map2d(*map, setup->grid, setup->fields, p, initial, t_start, opt);
    Eigen::Index i = 0;
    for (std::size_t k = first; k < map->times.size(); ++k)
      for (std::size_t c = 0; c < map->phi[k].size(); ++c)
        if (!std::isnan(map->phi[k][c])) f[i++] = m.phi[k][c] - map->phi[k][c];
  }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    const Model2DParams p = unpack(x);
    if (!(p.diffusivity > 0.0) || !std::isfinite(p.diffusivity) || !std::isfinite(p.q) ||
        !std::isfinite(p.gravity_speed))
      return -1;
    return fit_common::guarded([&] { residual(p, f); });
  }
};

}  // namespace

GridMapLayout grid_map_layout(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  GridMapLayout l;
  const bool radial = t.has("r_center");
  if (!radial && !t.has("y_center"))
    throw InputError(
        fmt::format("map '{}' is not an analyze --grid r,z or y,z map (no column r_center or y_center)", path));
  l.grid.geometry = radial ? Geometry::axisymmetric : Geometry::planar;
  const char* axis = radial ? "r" : "y";
  l.x_center = fmt::format("{}_center", axis);
  const std::vector<double>& xlo = t.column(fmt::format("{}_lo", axis));
  const std::vector<double>& xhi = t.column(fmt::format("{}_hi", axis));
  const std::vector<double>& zlo = t.column("z_lo");
  const std::vector<double>& zhi = t.column("z_hi");
  if (t.rows() == 0) throw InputError(fmt::format("map '{}' has no data rows", path));
  l.grid.x_min = *std::min_element(xlo.begin(), xlo.end());
  l.grid.x_max = *std::max_element(xhi.begin(), xhi.end());
  l.grid.z_min = *std::min_element(zlo.begin(), zlo.end());
  l.grid.z_max = *std::max_element(zhi.begin(), zhi.end());
  l.grid.nx = static_cast<int>(distinct(t.column(l.x_center)).size());
  l.grid.nz = static_cast<int>(distinct(t.column("z_center")).size());
  return l;
}

Map2D read_grid_map(const std::string& path, const GridMapLayout& layout, const std::string& phi) {
  const CsvTable t = CsvTable::read(path);
  if (!t.has("t"))
    throw InputError(
        fmt::format("map '{}' has no column t: give a space-time map (analyze --grid ... --window DT)", path));
  if (!t.has(phi)) {
    std::string present;
    for (const std::string& name : t.names())
      if (name.rfind("phi_", 0) == 0)
        present = present.empty() ? name.substr(4) : fmt::format("{}, {}", present, name.substr(4));
    throw InputError(fmt::format("map '{}' has no column '{}'; species in the map: {}", path, phi,
                                 present.empty() ? "none" : present));
  }
  const std::vector<double>& tc = t.column("t");
  const std::vector<double>& xc = t.column(layout.x_center);
  const std::vector<double>& zc = t.column(layout.z_center);
  const std::vector<double>& pc = t.column(phi);
  Map2D m;
  m.times = distinct(tc);
  const auto cells = static_cast<std::size_t>(layout.grid.nx * layout.grid.nz);
  if (t.rows() != m.times.size() * cells)
    throw InputError(fmt::format("map '{}': {} rows, but {} windows x {} cells need {}", path, t.rows(), m.times.size(),
                                 cells, m.times.size() * cells));
  m.phi.assign(m.times.size(), std::vector<double>(cells, kNaN));
  std::vector<std::vector<char>> seen(m.times.size(), std::vector<char>(cells, 0));
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const long c = cell_of(layout.grid, xc[r], zc[r]);
    if (c < 0 || !std::isfinite(tc[r]))
      throw InputError(fmt::format("{}:{}: ({} = {}, z = {}) is not a cell centre of the grid", path, t.line_of(r),
                                   layout.x_center, xc[r], zc[r]));
    if (!std::isnan(pc[r]) && !(pc[r] >= 0.0 && pc[r] <= 1.0))
      throw InputError(
          fmt::format("{}:{}: {} = {}; allowed: 0 <= {} <= 1, or nan (no data)", path, t.line_of(r), phi, pc[r], phi));
    const auto k = static_cast<std::size_t>(std::lower_bound(m.times.begin(), m.times.end(), tc[r]) - m.times.begin());
    const auto cc = static_cast<std::size_t>(c);
    if (seen[k][cc] != 0)
      throw InputError(
          fmt::format("{}:{}: window t = {}, cell ({}, {}) appears twice", path, t.line_of(r), tc[r], xc[r], zc[r]));
    seen[k][cc] = 1;
    m.phi[k][cc] = pc[r];
  }
  if (m.times.front() < 0.0) throw InputError(fmt::format("map '{}': time {} < 0", path, m.times.front()));
  return m;
}

Fields2D fields_from_grid_map(const std::string& path, const GridMapLayout& layout, double rho_material,
                              const FieldColumns& columns) {
  if (!(rho_material > 0.0) || !std::isfinite(rho_material))
    throw InputError(fmt::format("rho_material {}: must be > 0 (kg/m^3)", rho_material));
  const CsvTable t = CsvTable::read(path);
  const std::vector<double>& xc = t.column(layout.x_center);
  const std::vector<double>& zc = t.column(layout.z_center);
  const std::vector<double>& fc = t.column("f_mix");
  const std::vector<double>& sc = t.column(columns.sigma);
  const bool vel = columns.velocity;
  const std::vector<double>* uxc = vel ? &t.column(columns.ux) : nullptr;
  const std::vector<double>* uzc = vel ? &t.column(columns.uz) : nullptr;
  const auto cells = static_cast<std::size_t>(layout.grid.nx * layout.grid.nz);
  std::vector<double> f_sum(cells, 0), s_sum(cells, 0), ux_sum(cells, 0), uz_sum(cells, 0), fu_sum(cells, 0);
  std::vector<int> f_n(cells, 0), s_n(cells, 0);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const long c = cell_of(layout.grid, xc[r], zc[r]);
    if (c < 0)
      throw InputError(fmt::format("{}:{}: ({} = {}, z = {}) is not a cell centre of the grid", path, t.line_of(r),
                                   layout.x_center, xc[r], zc[r]));
    const auto cc = static_cast<std::size_t>(c);
    if (!std::isfinite(fc[r])) continue;
    f_sum[cc] += fc[r];
    ++f_n[cc];
    if (fc[r] == 0.0) {
      ++s_n[cc];
      continue;
    }
    if (std::isfinite(sc[r])) {
      s_sum[cc] += sc[r];
      ++s_n[cc];
    }
    if (vel && std::isfinite((*uxc)[r]) && std::isfinite((*uzc)[r])) {
      ux_sum[cc] += fc[r] * (*uxc)[r];
      uz_sum[cc] += fc[r] * (*uzc)[r];
      fu_sum[cc] += fc[r];
    }
  }
  Fields2D f;
  f.sigma_k.resize(cells);
  f.rho.resize(cells);
  if (vel) {
    f.ux.assign(cells, 0.0);
    f.uz.assign(cells, 0.0);
  }
  for (std::size_t c = 0; c < cells; ++c) {
    const double fm = f_n[c] > 0 ? f_sum[c] / f_n[c] : 0.0;
    if (!(fm > 0.0) || s_n[c] == 0)
      throw InputError(fmt::format(
          "map '{}': cell {} (x index {}, z index {}) holds no particles in any window; keep the "
          "grid inside the bed (analyze --range, --range2)",
          path, c, c % static_cast<std::size_t>(layout.grid.nx), c / static_cast<std::size_t>(layout.grid.nx)));
    f.rho[c] = rho_material * fm;
    f.sigma_k[c] = s_sum[c] / s_n[c];
    if (vel && fu_sum[c] > 0.0) {
      f.ux[c] = ux_sum[c] / fu_sum[c];
      f.uz[c] = uz_sum[c] / fu_sum[c];
    }
  }
  return f;
}

std::vector<double> shear_rate_from_grid_map(const std::string& path, const GridMapLayout& layout) {
  const bool axi = layout.grid.geometry == Geometry::axisymmetric;
  FieldColumns c;
  c.sigma = "f_mix";  // unused
  c.ux = axi ? "u_theta" : "u_mix";
  c.uz = c.ux;
  c.velocity = true;
  const Fields2D f = fields_from_grid_map(path, layout, 1.0, c);
  const Grid2D& g = layout.grid;
  const double dx = (g.x_max - g.x_min) / g.nx, dz = (g.z_max - g.z_min) / g.nz;
  auto idx = [&](int i, int k) { return static_cast<std::size_t>(k * g.nx + i); };
  auto value = [&](int i, int k) {  // ω (r–z) or u (y–z)
    return axi ? f.ux[idx(i, k)] / (g.x_min + (i + 0.5) * dx) : f.ux[idx(i, k)];
  };
  auto derivative = [&](int i, int k, bool along_x) {
    const int n = along_x ? g.nx : g.nz, j = along_x ? i : k;
    if (n < 2) return 0.0;
    const int lo = std::max(0, j - 1), hi = std::min(n - 1, j + 1);
    const double a = along_x ? value(lo, k) : value(i, lo), b = along_x ? value(hi, k) : value(i, hi);
    return (b - a) / ((hi - lo) * (along_x ? dx : dz));
  };
  std::vector<double> rate(f.ux.size());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double scale = axi ? g.x_min + (i + 0.5) * dx : 1.0;
      rate[idx(i, k)] = scale * std::hypot(derivative(i, k, true), derivative(i, k, false));
    }
  return rate;
}

ShearMobility shear_mobility_from_grid_map(const std::string& path, const GridMapLayout& layout) {
  ShearMobility m;
  m.w = shear_rate_from_grid_map(path, layout);
  m.rate_max = *std::max_element(m.w.begin(), m.w.end());
  if (!(m.rate_max > 0.0) || !std::isfinite(m.rate_max))
    throw InputError(
        fmt::format("grid map '{}': the time-averaged streamwise velocity ({}) does not shear (shear rate {} 1/s "
                    "at most): the shear mobility gamma_dot/gamma_dot_max needs a sheared flow",
                    path, layout.grid.geometry == Geometry::axisymmetric ? "u_theta" : "u_mix", m.rate_max));
  for (double& w : m.w) w /= m.rate_max;
  return m;
}

Map2D model_map2d(const Map2D& times, const Grid2D& grid, const Fields2D& fields, const Model2DParams& p,
                  const std::vector<double>& initial, double t_start, const IntegratorOptions& opt) {
  const Model2D model(grid, fields, p);
  Integrator integ(model.system(), initial, opt);
  Map2D out;
  out.times = times.times;
  for (const double t : times.times) {
    const double tt = std::max(0.0, t - t_start);
    if (tt > integ.time()) integ.advance_to(tt);
    out.phi.push_back(integ.phi());
  }
  return out;
}

std::string residual_csv2d(const Grid2D& grid, const Map2D& data, const Map2D& model) {
  std::ostringstream out;
  out << "t,x,z,phi_l_data,phi_l_model,residual\n";
  const double dx = (grid.x_max - grid.x_min) / grid.nx, dz = (grid.z_max - grid.z_min) / grid.nz;
  for (std::size_t k = 0; k < data.times.size(); ++k)
    for (int m = 0; m < grid.nz; ++m)
      for (int i = 0; i < grid.nx; ++i) {
        const auto c = static_cast<std::size_t>(m * grid.nx + i);
        out << format17(data.times[k]) << ',' << format17(grid.x_min + (i + 0.5) * dx) << ','
            << format17(grid.z_min + (m + 0.5) * dz) << ',' << format17(data.phi[k][c]) << ','
            << format17(model.phi[k][c]) << ',' << format17(data.phi[k][c] - model.phi[k][c]) << '\n';
      }
  return out.str();
}

Fit2DResult fit_map2d(const Map2D& map, const Fit2DSetup& setup) {
  if (!(setup.d0 > 0.0)) throw InputError(fmt::format("--D0 {}: the starting D must be > 0 (m^2/s)", setup.d0));
  const auto cells = static_cast<std::size_t>(setup.grid.nx * setup.grid.nz);
  if (map.times.empty()) throw InputError("fit2d map: no frames");
  for (const auto& row : map.phi)
    if (row.size() != cells) throw InputError("fit2d map: a frame does not match the grid");
  Fit2DResult r;
  const fit_common::Start start = fit_common::model_start(map.times, map.phi, cells, setup.from_first_frame, setup.phi0,
                                                          "fit2d map", "fit2d map: the first frame has no data");
  r.phi0 = start.phi0;
  const std::vector<double>& initial = start.initial;
  const double t_start = start.t_start;
  IntegratorOptions opt = setup.integrator;
  if (!(opt.dt_max > 0.0)) opt.dt_max = fit_common::default_dt_max(map.times, t_start);
  Residuals2D f{&map, &setup, initial, t_start, setup.from_first_frame ? 1U : 0U, opt};
  const int p = f.inputs();
  const int m = f.values();
  if (m <= p) throw InputError(fmt::format("fit2d map: {} points cannot determine {} parameters", m, p));
  Eigen::VectorXd x(p);
  x[0] = setup.q0 / f.q_scale();
  x[1] = std::log(setup.d0);
  if (setup.fit_gravity) x[2] = setup.s0 / f.s_scale();
  const fit_common::Minimum min = fit_common::minimize(f, x);
  const Model2DParams best = f.unpack(x);
  r.names = {"q", "D"};
  r.raw_values = {best.q, best.diffusivity};
  if (setup.fit_gravity) {
    r.names.emplace_back("s_g");
    r.raw_values.push_back(best.gravity_speed);
  }
  auto params_of = [&](const std::vector<double>& v) {
    Model2DParams q;
    q.q = v[0];
    q.diffusivity = v[1];
    q.gravity_speed = setup.fit_gravity ? v[2] : setup.s0;
    return q;
  };
  // Jacobian in the physical parameters at the optimum, by central differences; s_g may be 0, so
  // its step is relative to its scale.
  Eigen::VectorXd f0(m);
  f.residual(best, f0);
  const Eigen::MatrixXd jac = fit_common::physical_jacobian(
      r.raw_values, m, [&](const std::vector<double>& v, Eigen::VectorXd& out) { f.residual(params_of(v), out); },
      [&](int k) { return k == 2 ? 1e-3 * f.s_scale() : 1e-300; });
  r.fitted_frames = static_cast<int>(map.times.size() - f.first);
  r.missing = r.fitted_frames * static_cast<int>(cells) - m;
  const fit::Covariance cov = fit_common::set_statistics(r, f0, jac);
  const Grid2D& g = setup.grid;
  const double dx = (g.x_max - g.x_min) / g.nx, dz = (g.z_max - g.z_min) / g.nz;
  fit_common::conclude(r, min, cov, std::min(dx, dz), std::max(g.x_max - g.x_min, g.z_max - g.z_min),
                       map.times.back() - t_start);
  const double mean_fitted = fit_common::mean_defined(map.phi, f.first);
  double base = 0;
  for (std::size_t k = f.first; k < map.times.size(); ++k)
    for (const double v : map.phi[k])
      if (!std::isnan(v)) base += (v - mean_fitted) * (v - mean_fitted);
  r.baseline_rms = std::sqrt(base / m);
  r.evaluations = f.evaluations;
  r.model = model_map2d(map, setup.grid, setup.fields, best, initial, t_start, opt);
  r.residual = map;
  for (std::size_t k = 0; k < map.times.size(); ++k)
    for (std::size_t c = 0; c < cells; ++c)
      r.residual.phi[k][c] = k < f.first ? kNaN : map.phi[k][c] - r.model.phi[k][c];
  const auto from = static_cast<std::ptrdiff_t>(f.first);
  r.residual_autocorrelation =
      lag1_autocorrelation(fit_common::Rows(r.residual.phi.begin() + from, r.residual.phi.end()));
  r.std_error_inflation = fit_common::std_error_inflation(r.residual_autocorrelation);
  Fit2DSetup again = setup;
  again.integrator = opt;
  again.bootstrap.replicates = 0;
  BootstrapOptions boot = setup.bootstrap;
  if (!r.converged) boot.replicates = 0;  // no spread of a non-result
  again.q0 = best.q;
  again.d0 = best.diffusivity;
  if (setup.fit_gravity) again.s0 = best.gravity_speed;
  r.bootstrap = fit_common::refit_bootstrap(map, r.model.phi, r.residual.phi, f.first, boot,
                                            [&](const Map2D& rep) { return fit_map2d(rep, again); });
  return r;
}

}  // namespace demix::continuum
