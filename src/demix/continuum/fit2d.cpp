#include "demix/continuum/fit2d.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "demix/continuum/csv.hpp"
#include "demix/continuum/eigen.hpp"
#include "demix/core/error.hpp"

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <unsupported/Eigen/NonLinearOptimization>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace demix::continuum {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> distinct(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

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
  using Scalar = double;
  const Map2D* map;
  const Fit2DSetup* setup;
  std::vector<double> initial;
  double t_start;
  std::size_t first;
  IntegratorOptions opt;
  mutable int evaluations = 0;

  int inputs() const { return setup->fit_gravity ? 3 : 2; }
  int values() const {
    int n = 0;
    for (std::size_t k = first; k < map->times.size(); ++k)
      for (const double v : map->phi[k]) n += std::isnan(v) ? 0 : 1;
    return n;
  }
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
    try {
      residual(p, f);
    } catch (const SimulationError&) {
      return -1;
    }
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& jac) const {
    const Eigen::Index m = values();
    Eigen::VectorXd fp(m), fm(m);
    for (Eigen::Index p = 0; p < x.size(); ++p) {
      const double step = 1e-6 * std::max(1.0, std::abs(x[p]));
      Eigen::VectorXd xp = x, xm = x;
      xp[p] += step;
      xm[p] -= step;
      if ((*this)(xp, fp) != 0 || (*this)(xm, fm) != 0) return -1;
      jac.col(p) = (fp - fm) / (2.0 * step);
    }
    return 0;
  }
};

}  // namespace

GridMapLayout grid_map_layout(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  GridMapLayout l;
  const bool radial = t.has("r_center");
  if (!radial && !t.has("y_center"))
    throw InputError(fmt::format(
        "map '{}' is not an analyze --grid r,z or y,z map (no column r_center or y_center)", path));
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
    throw InputError(fmt::format(
        "map '{}' has no column t: give a space-time map (analyze --grid ... --window DT)", path));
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
    throw InputError(fmt::format("map '{}': {} rows, but {} windows x {} cells need {}", path,
                                 t.rows(), m.times.size(), cells, m.times.size() * cells));
  m.phi.assign(m.times.size(), std::vector<double>(cells, kNaN));
  std::vector<std::vector<char>> seen(m.times.size(), std::vector<char>(cells, 0));
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const long c = cell_of(layout.grid, xc[r], zc[r]);
    if (c < 0 || !std::isfinite(tc[r]))
      throw InputError(fmt::format("{}:{}: ({} = {}, z = {}) is not a cell centre of the grid",
                                   path, t.line_of(r), layout.x_center, xc[r], zc[r]));
    if (!std::isnan(pc[r]) && !(pc[r] >= 0.0 && pc[r] <= 1.0))
      throw InputError(fmt::format("{}:{}: {} = {}; allowed: 0 <= {} <= 1, or nan (no data)", path,
                                   t.line_of(r), phi, pc[r], phi));
    const auto k = static_cast<std::size_t>(
        std::lower_bound(m.times.begin(), m.times.end(), tc[r]) - m.times.begin());
    const auto cc = static_cast<std::size_t>(c);
    if (seen[k][cc] != 0)
      throw InputError(fmt::format("{}:{}: window t = {}, cell ({}, {}) appears twice", path,
                                   t.line_of(r), tc[r], xc[r], zc[r]));
    seen[k][cc] = 1;
    m.phi[k][cc] = pc[r];
  }
  if (m.times.front() < 0.0)
    throw InputError(fmt::format("map '{}': time {} < 0", path, m.times.front()));
  return m;
}

Fields2D fields_from_grid_map(const std::string& path, const GridMapLayout& layout,
                              double rho_material, const FieldColumns& columns) {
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
  std::vector<double> f_sum(cells, 0), s_sum(cells, 0), ux_sum(cells, 0), uz_sum(cells, 0),
      fu_sum(cells, 0);
  std::vector<int> f_n(cells, 0), s_n(cells, 0);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const long c = cell_of(layout.grid, xc[r], zc[r]);
    if (c < 0)
      throw InputError(fmt::format("{}:{}: ({} = {}, z = {}) is not a cell centre of the grid",
                                   path, t.line_of(r), layout.x_center, xc[r], zc[r]));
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
          path, c, c % static_cast<std::size_t>(layout.grid.nx),
          c / static_cast<std::size_t>(layout.grid.nx)));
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
    const double a = along_x ? value(lo, k) : value(i, lo),
                 b = along_x ? value(hi, k) : value(i, hi);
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

Map2D model_map2d(const Map2D& times, const Grid2D& grid, const Fields2D& fields,
                  const Model2DParams& p, const std::vector<double>& initial, double t_start,
                  const IntegratorOptions& opt) {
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
            << format17(model.phi[k][c]) << ',' << format17(data.phi[k][c] - model.phi[k][c])
            << '\n';
      }
  return out.str();
}

Fit2DResult fit_map2d(const Map2D& map, const Fit2DSetup& setup) {
  if (!(setup.d0 > 0.0))
    throw InputError(fmt::format("--D0 {}: the starting D must be > 0 (m^2/s)", setup.d0));
  const auto cells = static_cast<std::size_t>(setup.grid.nx * setup.grid.nz);
  if (map.times.empty()) throw InputError("fit2d map: no frames");
  for (const auto& row : map.phi)
    if (row.size() != cells) throw InputError("fit2d map: a frame does not match the grid");
  Fit2DResult r;
  std::vector<double> initial;
  double t_start = 0.0;
  auto mean_of = [](const std::vector<std::vector<double>>& rows, std::size_t from) {
    double s = 0;
    int n = 0;
    for (std::size_t k = from; k < rows.size(); ++k)
      for (const double v : rows[k])
        if (!std::isnan(v)) {
          s += v;
          ++n;
        }
    return n > 0 ? s / n : kNaN;
  };
  if (setup.from_first_frame) {
    if (map.times.size() < 2)
      throw InputError("fit2d map: starting from the first frame needs at least 2 frames");
    const std::vector<std::vector<double>> first{map.phi.front()};
    r.phi0 = mean_of(first, 0);
    if (std::isnan(r.phi0)) throw InputError("fit2d map: the first frame has no data");
    initial = map.phi.front();
    for (double& v : initial)
      if (std::isnan(v)) v = r.phi0;
    t_start = map.times.front();
  } else if (setup.phi0 >= 0.0) {
    if (!(setup.phi0 <= 1.0))
      throw InputError(fmt::format("--phi0 {}: allowed 0 <= phi0 <= 1", setup.phi0));
    r.phi0 = setup.phi0;
  } else {
    r.phi0 = mean_of(map.phi, 0);
    if (std::isnan(r.phi0)) throw InputError("fit2d map: every cell is nan (no data)");
  }
  if (initial.empty()) initial.assign(cells, r.phi0);
  IntegratorOptions opt = setup.integrator;
  if (!(opt.dt_max > 0.0)) {
    double gap = map.times.front() > t_start ? map.times.front() - t_start
                                             : std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < map.times.size(); ++k)
      gap = std::min(gap, map.times[k] - map.times[k - 1]);
    opt.dt_max = std::isfinite(gap) ? gap / 20.0 : 1.0;
  }
  Residuals2D f{&map, &setup, initial, t_start, setup.from_first_frame ? 1U : 0U, opt};
  const int p = f.inputs();
  const int m = f.values();
  if (m <= p)
    throw InputError(fmt::format("fit2d map: {} points cannot determine {} parameters", m, p));
  Eigen::VectorXd x(p);
  x[0] = setup.q0 / f.q_scale();
  x[1] = std::log(setup.d0);
  if (setup.fit_gravity) x[2] = setup.s0 / f.s_scale();
  Eigen::LevenbergMarquardt<Residuals2D> lm(f);
  lm.parameters.xtol = 1e-10;
  lm.parameters.ftol = 1e-12;
  lm.parameters.maxfev = 400;
  const int status = lm.minimize(x);
  r.converged = status >= 1 && status <= 4;
  const Model2DParams best = f.unpack(x);
  r.names = {"q", "D"};
  r.values = {best.q, best.diffusivity};
  if (setup.fit_gravity) {
    r.names.emplace_back("s_g");
    r.values.push_back(best.gravity_speed);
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
  Eigen::VectorXd f0(m), fp(m), fm(m);
  f.residual(best, f0);
  Eigen::MatrixXd jac(m, p);
  for (int k = 0; k < p; ++k) {
    std::vector<double> hi = r.values, lo = r.values;
    const auto kk = static_cast<std::size_t>(k);
    const double scale = k == 2 ? std::max(std::abs(r.values[kk]), 1e-3 * f.s_scale())
                                : std::max(std::abs(r.values[kk]), 1e-300);
    const double step = 1e-5 * scale;
    hi[kk] += step;
    lo[kk] -= step;
    f.residual(params_of(hi), fp);
    f.residual(params_of(lo), fm);
    jac.col(k) = (fp - fm) / (2.0 * step);
  }
  r.points = m;
  r.dof = m - p;
  r.fitted_frames = static_cast<int>(map.times.size() - f.first);
  r.missing = r.fitted_frames * static_cast<int>(cells) - m;
  r.rss = f0.squaredNorm();
  r.residual_std = std::sqrt(r.rss / r.dof);
  r.residual_rms = std::sqrt(r.rss / m);
  const double mean_fitted = mean_of(map.phi, f.first);
  double base = 0;
  for (std::size_t k = f.first; k < map.times.size(); ++k)
    for (const double v : map.phi[k])
      if (!std::isnan(v)) base += (v - mean_fitted) * (v - mean_fitted);
  r.baseline_rms = std::sqrt(base / m);
  const Eigen::MatrixXd jtj = jac.transpose() * jac;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(jtj);
  const auto np = static_cast<std::size_t>(p);
  r.covariance.assign(np, std::vector<double>(np, kNaN));
  r.std_errors.assign(np, kNaN);
  if (lu.isInvertible()) {
    const Eigen::MatrixXd cov = lu.inverse() * (r.rss / r.dof);
    for (int i = 0; i < p; ++i) {
      for (int j = 0; j < p; ++j)
        r.covariance[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = cov(i, j);
      r.std_errors[static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, cov(i, i)));
    }
  }
  r.evaluations = f.evaluations;
  r.model = model_map2d(map, setup.grid, setup.fields, best, initial, t_start, opt);
  r.residual = map;
  for (std::size_t k = 0; k < map.times.size(); ++k)
    for (std::size_t c = 0; c < cells; ++c)
      r.residual.phi[k][c] = k < f.first ? kNaN : map.phi[k][c] - r.model.phi[k][c];
  const auto from = static_cast<std::ptrdiff_t>(f.first);
  const std::vector<std::vector<double>> model_rows(r.model.phi.begin() + from, r.model.phi.end());
  const std::vector<std::vector<double>> residual_rows(r.residual.phi.begin() + from,
                                                       r.residual.phi.end());
  r.residual_autocorrelation = lag1_autocorrelation(residual_rows);
  const double rho = std::min(r.residual_autocorrelation, 0.999);
  r.std_error_inflation = rho > 0.0 ? std::sqrt((1.0 + rho) / (1.0 - rho)) : 1.0;
  Fit2DSetup again = setup;
  again.integrator = opt;
  again.bootstrap.replicates = 0;
  again.q0 = best.q;
  again.d0 = best.diffusivity;
  if (setup.fit_gravity) again.s0 = best.gravity_speed;
  r.bootstrap =
      block_bootstrap(model_rows, residual_rows, setup.bootstrap,
                      [&](const std::vector<std::vector<double>>& rows) -> std::vector<double> {
                        Map2D rep = map;
                        std::copy(rows.begin(), rows.end(), rep.phi.begin() + from);
                        try {
                          const Fit2DResult fr = fit_map2d(rep, again);
                          if (!fr.converged) return {};
                          return fr.values;
                        } catch (const SimulationError&) {
                          return {};
                        }
                      });
  return r;
}

}  // namespace demix::continuum
