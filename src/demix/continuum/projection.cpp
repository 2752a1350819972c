#include "demix/continuum/projection.hpp"

#include <fmt/format.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "demix/core/error.hpp"

namespace demix::continuum {

namespace {

/// Face geometry of the model's discretisation (model2d.cpp): areas per unit depth (y–z) or per
/// radian (r–z), centre distances.
struct Geom {
  int nx, nz;
  double dx, dz, x_min;
  bool axi;
  explicit Geom(const Grid2D& g)
      : nx(g.nx),
        nz(g.nz),
        dx((g.x_max - g.x_min) / g.nx),
        dz((g.z_max - g.z_min) / g.nz),
        x_min(g.x_min),
        axi(g.geometry == Geometry::axisymmetric) {
    if (g.nx < 1 || g.nz < 1) throw InputError(fmt::format("grid {} x {}: need nx, nz >= 1", g.nx, g.nz));
    if (!(g.x_max > g.x_min) || !(g.z_max > g.z_min)) throw InputError("grid: need x_max > x_min and z_max > z_min");
  }
  [[nodiscard]] double xf(int i) const { return x_min + i * dx; }
  /// Area of the x-face between cells i and i+1.
  [[nodiscard]] double area_x(int i) const { return (axi ? xf(i + 1) : 1.0) * dz; }
  /// Area of a z-face over column i.
  [[nodiscard]] double area_z(int i) const { return axi ? 0.5 * (xf(i + 1) * xf(i + 1) - xf(i) * xf(i)) : dx; }
  [[nodiscard]] std::size_t cell(int i, int k) const { return static_cast<std::size_t>(k * nx + i); }
  [[nodiscard]] std::size_t fx(int i, int k) const { return static_cast<std::size_t>(k * (nx - 1) + i); }
  [[nodiscard]] std::size_t fz(int i, int k) const { return static_cast<std::size_t>(k * nx + i); }
  [[nodiscard]] std::size_t nfx() const { return static_cast<std::size_t>((nx - 1) * nz); }
  [[nodiscard]] std::size_t nfz() const { return static_cast<std::size_t>(nx * (nz - 1)); }
  void check(const FaceFluxes2D& u) const {
    if (u.x.size() != nfx() || u.z.size() != nfz())
      throw InputError(fmt::format("face fluxes: {} x-faces and {} z-faces given, the grid has {} and {}", u.x.size(),
                                   u.z.size(), nfx(), nfz()));
  }
};

double max_abs(const std::vector<double>& a, double m = 0.0) {
  for (const double v : a) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace

FaceFluxes2D face_fluxes(const Grid2D& grid, const std::vector<double>& ux, const std::vector<double>& uz) {
  const Geom g(grid);
  const auto n = static_cast<std::size_t>(g.nx * g.nz);
  if (ux.size() != n || uz.size() != n)
    throw InputError(fmt::format("velocities: u_x/u_z have {}/{} values, the grid {} cells", ux.size(), uz.size(), n));
  FaceFluxes2D u;
  u.x.resize(g.nfx());
  u.z.resize(g.nfz());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i + 1 < g.nx; ++i) u.x[g.fx(i, k)] = g.area_x(i) * 0.5 * (ux[g.cell(i, k)] + ux[g.cell(i + 1, k)]);
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) u.z[g.fz(i, k)] = g.area_z(i) * 0.5 * (uz[g.cell(i, k)] + uz[g.cell(i, k + 1)]);
  return u;
}

std::vector<double> discrete_divergence(const Grid2D& grid, const FaceFluxes2D& u) {
  const Geom g(grid);
  g.check(u);
  std::vector<double> div(static_cast<std::size_t>(g.nx * g.nz), 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i + 1 < g.nx; ++i) {
      div[g.cell(i, k)] += u.x[g.fx(i, k)];
      div[g.cell(i + 1, k)] -= u.x[g.fx(i, k)];
    }
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      div[g.cell(i, k)] += u.z[g.fz(i, k)];
      div[g.cell(i, k + 1)] -= u.z[g.fz(i, k)];
    }
  return div;
}

double flux_norm(const Grid2D& grid, const FaceFluxes2D& u) {
  const Geom g(grid);
  g.check(u);
  double s = 0.0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i + 1 < g.nx; ++i) s += u.x[g.fx(i, k)] * u.x[g.fx(i, k)] * g.dx / g.area_x(i);
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) s += u.z[g.fz(i, k)] * u.z[g.fz(i, k)] * g.dz / g.area_z(i);
  return std::sqrt(s);
}

FlowProjection project_fluxes(const Grid2D& grid, const FaceFluxes2D& u) {
  const Geom g(grid);
  g.check(u);
  if (g.axi && grid.x_min < 0.0)
    throw InputError(fmt::format("axisymmetric grid: r_min = {} must be >= 0", grid.x_min));
  const int n = g.nx * g.nz;
  const std::vector<double> div = discrete_divergence(grid, u);
  const double scale = std::max(max_abs(u.x), max_abs(u.z));
  FlowProjection out;
  out.norm_original = flux_norm(grid, u);
  out.divergence_before = scale > 0.0 ? max_abs(div) / scale : 0.0;
  // K p = −B U with K the graph Laplacian of the face weights w_f = A_f/d_f (B G = −K), p_0 = 0:
  // cell 0's row and column are dropped (its neighbours keep their diagonal terms).
  std::vector<double> p(static_cast<std::size_t>(n), 0.0);
  if (n > 1 && scale > 0.0) {
    std::vector<Eigen::Triplet<double>> trip;
    auto link = [&](std::size_t a, std::size_t b, double w) {
      if (a != 0) trip.emplace_back(static_cast<int>(a) - 1, static_cast<int>(a) - 1, w);
      if (b != 0) trip.emplace_back(static_cast<int>(b) - 1, static_cast<int>(b) - 1, w);
      if (a != 0 && b != 0) {
        trip.emplace_back(static_cast<int>(a) - 1, static_cast<int>(b) - 1, -w);
        trip.emplace_back(static_cast<int>(b) - 1, static_cast<int>(a) - 1, -w);
      }
    };
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i + 1 < g.nx; ++i) link(g.cell(i, k), g.cell(i + 1, k), g.area_x(i) / g.dx);
    for (int k = 0; k + 1 < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) link(g.cell(i, k), g.cell(i, k + 1), g.area_z(i) / g.dz);
    Eigen::SparseMatrix<double> K(n - 1, n - 1);
    K.setFromTriplets(trip.begin(), trip.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(K);
    if (ldlt.info() != Eigen::Success) throw SimulationError("flow projection: the Laplacian factorisation failed");
    Eigen::VectorXd rhs(n - 1);
    for (int c = 1; c < n; ++c) rhs[c - 1] = -div[static_cast<std::size_t>(c)];
    Eigen::VectorXd x = ldlt.solve(rhs);
    // One step of iterative refinement: the residual of the direct solve down to round-off.
    const Eigen::VectorXd r = rhs - K * x;
    x += ldlt.solve(r);
    for (int c = 1; c < n; ++c) p[static_cast<std::size_t>(c)] = x[c - 1];
  }
  out.flux = u;
  FaceFluxes2D removed;
  removed.x.assign(g.nfx(), 0.0);
  removed.z.assign(g.nfz(), 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i + 1 < g.nx; ++i)
      removed.x[g.fx(i, k)] = g.area_x(i) / g.dx * (p[g.cell(i + 1, k)] - p[g.cell(i, k)]);
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) removed.z[g.fz(i, k)] = g.area_z(i) / g.dz * (p[g.cell(i, k + 1)] - p[g.cell(i, k)]);
  for (std::size_t f = 0; f < g.nfx(); ++f) out.flux.x[f] -= removed.x[f];
  for (std::size_t f = 0; f < g.nfz(); ++f) out.flux.z[f] -= removed.z[f];
  out.norm_removed = flux_norm(grid, removed);
  out.removed_fraction = out.norm_original > 0.0 ? out.norm_removed / out.norm_original : 0.0;
  // U − G p is divergence-free up to the residual of the Poisson solve, ≈ ε ‖K‖ ‖p‖ with p growing
  // like N² U; its streamfunction, zero on all four walls, takes that residual out (it changes the
  // z-fluxes of the last column by it) and the fluxes taken back from ψ are divergence-free to
  // ε |ψ| ≈ N ε U: the flow the model carries is exactly the streamfunction's.
  out.streamfunction = streamfunction_from_fluxes(grid, out.flux);
  out.flux = fluxes_from_streamfunction(grid, out.streamfunction);
  out.divergence_after = scale > 0.0 ? max_abs(discrete_divergence(grid, out.flux)) / scale : 0.0;
  return out;
}

FlowProjection project_flow(const Grid2D& grid, const std::vector<double>& ux, const std::vector<double>& uz) {
  return project_fluxes(grid, face_fluxes(grid, ux, uz));
}

std::vector<double> streamfunction_from_fluxes(const Grid2D& grid, const FaceFluxes2D& u) {
  const Geom g(grid);
  g.check(u);
  // Model2D: x-face (i,k)|(i+1,k): U = ψ(i+1,k+1) − ψ(i+1,k); z-face (i,k)|(i,k+1):
  // U = −(ψ(i+1,k+1) − ψ(i,k+1)). ψ = 0 on the left, bottom and top walls; each interior corner
  // row k is summed along x from the left wall; the right wall and the x-faces then hold when
  // B U = 0 (to round-off). The right wall is then set to ψ = 0 as well, which puts what is left of
  // the divergence (round-off, or the residual of a Poisson solve) into the last column's z-faces.
  const int cx = g.nx + 1;
  std::vector<double> psi(static_cast<std::size_t>(cx * (g.nz + 1)), 0.0);
  for (int k = 1; k < g.nz; ++k) {
    for (int i = 0; i + 1 < g.nx; ++i)
      psi[static_cast<std::size_t>(k * cx + i + 1)] = psi[static_cast<std::size_t>(k * cx + i)] - u.z[g.fz(i, k - 1)];
  }
  return psi;
}

FaceFluxes2D fluxes_from_streamfunction(const Grid2D& grid, const std::vector<double>& psi) {
  const Geom g(grid);
  const int cx = g.nx + 1;
  if (psi.size() != static_cast<std::size_t>(cx * (g.nz + 1)))
    throw InputError("streamfunction: needs (nx+1)(nz+1) corner values");
  auto at = [&](int i, int k) { return psi[static_cast<std::size_t>(k * cx + i)]; };
  FaceFluxes2D u;
  u.x.resize(g.nfx());
  u.z.resize(g.nfz());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i + 1 < g.nx; ++i) u.x[g.fx(i, k)] = at(i + 1, k + 1) - at(i + 1, k);
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) u.z[g.fz(i, k)] = -(at(i + 1, k + 1) - at(i, k + 1));
  return u;
}

FlowProjection project_fields_flow(const Grid2D& grid, Fields2D& fields) {
  FlowProjection pr = project_flow(grid, fields.ux, fields.uz);
  fields.streamfunction = pr.streamfunction;
  fields.ux.clear();
  fields.uz.clear();
  return pr;
}

}  // namespace demix::continuum
