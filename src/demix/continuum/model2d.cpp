#include "demix/continuum/model2d.hpp"

#include <fmt/format.h>

#include <cmath>

#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace demix::continuum {

double gray_thornton_speed(double g, double incline_rad, double c_d) {
  if (!(c_d > 0.0)) throw InputError(fmt::format("c_D {}: the drag coefficient must be > 0 (1/s)", c_d));
  return g * std::cos(incline_rad) / c_d;
}

Model2D::Model2D(const Grid2D& grid, const Fields2D& fields, const Model2DParams& p) : grid_(grid) {
  if (grid.nx < 1 || grid.nz < 1) throw InputError(fmt::format("grid {} x {}: need nx, nz >= 1", grid.nx, grid.nz));
  if (!(grid.x_max > grid.x_min) || !(grid.z_max > grid.z_min))
    throw InputError(
        fmt::format("grid x [{}, {}], z [{}, {}]: need max > min", grid.x_min, grid.x_max, grid.z_min, grid.z_max));
  if (grid.geometry == Geometry::axisymmetric && grid.x_min < 0.0)
    throw InputError(fmt::format("axisymmetric grid: r_min = {} must be >= 0", grid.x_min));
  if (!(p.diffusivity > 0.0)) throw InputError(fmt::format("D {}: must be > 0 (m^2/s)", p.diffusivity));
  const auto n = static_cast<std::size_t>(grid.nx * grid.nz);
  if (fields.sigma_k.size() != n || fields.rho.size() != n)
    throw InputError(fmt::format("2-D fields: sigma_k/rho have {}/{} values, the grid {} cells", fields.sigma_k.size(),
                                 fields.rho.size(), n));
  const bool cell_velocity = !fields.ux.empty() || !fields.uz.empty();
  if (cell_velocity && (fields.ux.size() != n || fields.uz.size() != n))
    throw InputError(
        fmt::format("2-D fields: u_x/u_z have {}/{} values, the grid {} cells", fields.ux.size(), fields.uz.size(), n));
  const bool stream = !fields.streamfunction.empty();
  if (stream && fields.streamfunction.size() != static_cast<std::size_t>((grid.nx + 1) * (grid.nz + 1)))
    throw InputError("2-D fields: the streamfunction needs (nx+1)(nz+1) corner values");
  if (!fields.mobility.empty() && fields.mobility.size() != n)
    throw InputError(fmt::format("2-D fields: mobility has {} values, the grid {} cells", fields.mobility.size(), n));
  for (const double w : fields.mobility)
    if (!(w >= 0.0) || !std::isfinite(w))
      throw InputError(fmt::format("2-D fields: mobility {} is not a finite number >= 0", w));
  auto mob = [&](std::size_t a, std::size_t b) {
    return fields.mobility.empty() ? 1.0 : 0.5 * (fields.mobility[a] + fields.mobility[b]);
  };
  for (std::size_t c = 0; c < n; ++c)
    if (!(fields.rho[c] > 0.0))
      throw InputError(fmt::format("2-D fields: density {} in cell {} is not > 0", fields.rho[c], c));

  const double dx = (grid.x_max - grid.x_min) / grid.nx, dz = (grid.z_max - grid.z_min) / grid.nz;
  const bool axi = grid.geometry == Geometry::axisymmetric;
  auto xf = [&](int i) { return grid.x_min + i * dx; };  // face position i (0..nx)
  for (int i = 0; i < grid.nx; ++i) xc_.push_back(grid.x_min + (i + 0.5) * dx);
  for (int k = 0; k < grid.nz; ++k) zc_.push_back(grid.z_min + (k + 0.5) * dz);
  // Per-radian volumes and areas in r–z; per unit depth in y–z.
  auto ring = [&](int i) { return axi ? 0.5 * (xf(i + 1) * xf(i + 1) - xf(i) * xf(i)) : dx; };
  sys_.volume.resize(n);
  for (int k = 0; k < grid.nz; ++k)
    for (int i = 0; i < grid.nx; ++i) sys_.volume[index(i, k)] = ring(i) * dz;
  auto psi = [&](int i, int k) { return fields.streamfunction[static_cast<std::size_t>(k * (grid.nx + 1) + i)]; };
  for (int k = 0; k < grid.nz; ++k) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t c = index(i, k);
      if (i + 1 < grid.nx) {  // face normal to x between (i,k) and (i+1,k)
        const std::size_t r = index(i + 1, k);
        const double area = (axi ? xf(i + 1) : 1.0) * dz;
        Face f;
        f.left = static_cast<int>(c);
        f.right = static_cast<int>(r);
        const double rho_f = 0.5 * (fields.rho[c] + fields.rho[r]);
        f.seg = area * p.q * (fields.sigma_k[r] - fields.sigma_k[c]) / (dx * rho_f);
        f.diff = area * p.diffusivity * mob(c, r) / dx;
        if (stream) {
          f.vel = psi(i + 1, k + 1) - psi(i + 1, k);
        } else if (cell_velocity) {
          f.vel = area * 0.5 * (fields.ux[c] + fields.ux[r]);
        }
        sys_.faces.push_back(f);
      }
      if (k + 1 < grid.nz) {  // face normal to z between (i,k) and (i,k+1)
        const std::size_t t = index(i, k + 1);
        const double area = ring(i);
        Face f;
        f.left = static_cast<int>(c);
        f.right = static_cast<int>(t);
        const double rho_f = 0.5 * (fields.rho[c] + fields.rho[t]);
        f.seg = area * (p.q * (fields.sigma_k[t] - fields.sigma_k[c]) / (dz * rho_f) + p.gravity_speed * mob(c, t));
        f.diff = area * p.diffusivity * mob(c, t) / dz;
        if (stream) {
          f.vel = -(psi(i + 1, k + 1) - psi(i, k + 1));
        } else if (cell_velocity) {
          f.vel = area * 0.5 * (fields.uz[c] + fields.uz[t]);
        }
        sys_.faces.push_back(f);
      }
    }
  }
}

FieldColumns FieldColumns::analyze(const std::string& axis, const std::string& sigma) {
  FieldColumns c;
  c.x = axis + "_center";
  c.z = "z_center";
  c.sigma = sigma;
  // y–z: the Cartesian mean flow (v, w); r–z: the polar u_r that analyze writes for r–z cells, and w.
  c.ux = axis == "y" ? "v_mix" : "u_r";
  c.uz = "w_mix";
  c.velocity = true;
  return c;
}

Fields2D read_fields_csv(const std::string& path, const Grid2D& grid, double rho_material,
                         const FieldColumns& columns) {
  const CsvTable t = CsvTable::read(path);
  if (t.has("t"))
    throw InputError(
        fmt::format("fields '{}' has a column t (a space-time map): give time-averaged fields (no --window)", path));
  const std::vector<double>& x = t.column(columns.x);
  const std::vector<double>& z = t.column(columns.z);
  const std::vector<double>& s = t.column(columns.sigma);
  const bool has_rho = t.has("rho");
  if (!has_rho && !t.has("f_mix")) throw InputError(fmt::format("CSV file '{}' needs a column 'rho' or 'f_mix'", path));
  const std::vector<double>& rho_or_f = t.column(has_rho ? "rho" : "f_mix");
  const bool vel = columns.velocity && (t.has(columns.ux) || t.has(columns.uz));
  const auto n = static_cast<std::size_t>(grid.nx * grid.nz);
  if (t.rows() != n)
    throw InputError(
        fmt::format("fields '{}': {} rows, but the {} x {} grid has {} cells", path, t.rows(), grid.nx, grid.nz, n));
  Fields2D f;
  f.sigma_k.assign(n, std::nan(""));
  f.rho.assign(n, std::nan(""));
  if (vel) {
    f.ux.assign(n, 0.0);
    f.uz.assign(n, 0.0);
  }
  const double dx = (grid.x_max - grid.x_min) / grid.nx, dz = (grid.z_max - grid.z_min) / grid.nz;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double fi = (x[r] - grid.x_min) / dx - 0.5, fk = (z[r] - grid.z_min) / dz - 0.5;
    const long i = std::lround(fi), k = std::lround(fk);
    if (i < 0 || i >= grid.nx || k < 0 || k >= grid.nz || std::abs(fi - static_cast<double>(i)) > 1e-6 ||
        std::abs(fk - static_cast<double>(k)) > 1e-6)
      throw InputError(
          fmt::format("{}:{}: (x = {}, z = {}) is not a cell centre of the grid", path, t.line_of(r), x[r], z[r]));
    const auto c = static_cast<std::size_t>(k * grid.nx + i);
    if (!std::isnan(f.sigma_k[c]))
      throw InputError(fmt::format("{}:{}: cell (x = {}, z = {}) appears twice", path, t.line_of(r), x[r], z[r]));
    f.sigma_k[c] = s[r];
    f.rho[c] = has_rho ? rho_or_f[r] : rho_material * rho_or_f[r];
    if (!(f.rho[c] > 0.0))
      throw InputError(fmt::format("{}:{}: density {} kg/m^3 is not > 0 (an empty cell: keep the grid inside the bed)",
                                   path, t.line_of(r), f.rho[c]));
    if (!std::isfinite(f.sigma_k[c]))
      throw InputError(
          fmt::format("{}:{}: {} = {} is not a finite number", path, t.line_of(r), columns.sigma, f.sigma_k[c]));
    if (vel) {
      f.ux[c] = t.has(columns.ux) ? t.column(columns.ux)[r] : 0.0;
      f.uz[c] = t.has(columns.uz) ? t.column(columns.uz)[r] : 0.0;
      if (!std::isfinite(f.ux[c]) || !std::isfinite(f.uz[c]))
        throw InputError(fmt::format("{}:{}: velocity ({}, {}) is not finite", path, t.line_of(r), f.ux[c], f.uz[c]));
    }
  }
  return f;
}

}  // namespace demix::continuum
