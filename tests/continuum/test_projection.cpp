// The projection of a (DEM) mean flow onto a discretely divergence-free field with no wall flux
// (projection.hpp): it returns the divergence-free part of a known sum of a divergence-free field
// and a discrete gradient, leaves zero divergence in every cell, leaves a divergence-free field
// unchanged, and the 2-D model carried by a projected noisy flow conserves mass and stays bounded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "demix/continuum/model2d.hpp"
#include "demix/continuum/projection.hpp"

namespace dc = demix::continuum;

namespace {

dc::Grid2D make_grid(dc::Geometry geom, int nx, int nz) {
  dc::Grid2D g;
  g.geometry = geom;
  g.x_min = geom == dc::Geometry::planar ? -0.03 : 0.0;  // r–z down to the axis
  g.x_max = g.x_min + 0.06;
  g.nx = nx;
  g.z_min = 0.0;
  g.z_max = 0.04;
  g.nz = nz;
  return g;
}

double max_abs(const std::vector<double>& a) {
  double m = 0.0;
  for (const double v : a) m = std::max(m, std::abs(v));
  return m;
}

/// Fluxes of a random corner streamfunction vanishing on the walls (Model2D's convention).
dc::FaceFluxes2D solenoidal(const dc::Grid2D& g, std::mt19937& rng, double amp) {
  std::uniform_real_distribution<double> u(-amp, amp);
  const int cx = g.nx + 1;
  std::vector<double> psi(static_cast<std::size_t>(cx * (g.nz + 1)), 0.0);
  for (int k = 1; k < g.nz; ++k)
    for (int i = 1; i < g.nx; ++i) psi[static_cast<std::size_t>(k * cx + i)] = u(rng);
  auto at = [&](int i, int k) { return psi[static_cast<std::size_t>(k * cx + i)]; };
  dc::FaceFluxes2D f;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i + 1 < g.nx; ++i) f.x.push_back(at(i + 1, k + 1) - at(i + 1, k));
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) f.z.push_back(-(at(i + 1, k + 1) - at(i, k + 1)));
  return f;
}

/// (G p)_f = (A_f / d_f)(p_R − p_L) of a random cell potential p.
dc::FaceFluxes2D gradient(const dc::Grid2D& g, std::mt19937& rng, double amp) {
  std::uniform_real_distribution<double> u(-amp, amp);
  std::vector<double> p(static_cast<std::size_t>(g.nx * g.nz));
  for (double& v : p) v = u(rng);
  const bool axi = g.geometry == dc::Geometry::axisymmetric;
  const double dx = (g.x_max - g.x_min) / g.nx, dz = (g.z_max - g.z_min) / g.nz;
  auto xf = [&](int i) { return g.x_min + i * dx; };
  auto c = [&](int i, int k) { return p[static_cast<std::size_t>(k * g.nx + i)]; };
  dc::FaceFluxes2D f;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i + 1 < g.nx; ++i) f.x.push_back((axi ? xf(i + 1) : 1.0) * dz / dx * (c(i + 1, k) - c(i, k)));
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double area = axi ? 0.5 * (xf(i + 1) * xf(i + 1) - xf(i) * xf(i)) : dx;
      f.z.push_back(area / dz * (c(i, k + 1) - c(i, k)));
    }
  return f;
}

double max_diff(const dc::FaceFluxes2D& a, const dc::FaceFluxes2D& b) {
  double m = 0.0;
  for (std::size_t f = 0; f < a.x.size(); ++f) m = std::max(m, std::abs(a.x[f] - b.x[f]));
  for (std::size_t f = 0; f < a.z.size(); ++f) m = std::max(m, std::abs(a.z[f] - b.z[f]));
  return m;
}

double max_flux(const dc::FaceFluxes2D& a) { return std::max(max_abs(a.x), max_abs(a.z)); }

}  // namespace

TEST(FlowProjection, ReturnsTheDivergenceFreePartOfASolenoidalPlusGradientField) {
  std::mt19937 rng(7);
  for (const dc::Geometry geom : {dc::Geometry::planar, dc::Geometry::axisymmetric}) {
    const dc::Grid2D g = make_grid(geom, 24, 16);
    const dc::FaceFluxes2D sol = solenoidal(g, rng, 1e-5);
    const dc::FaceFluxes2D grad = gradient(g, rng, 1e-4);
    dc::FaceFluxes2D sum = sol;
    for (std::size_t f = 0; f < sum.x.size(); ++f) sum.x[f] += grad.x[f];
    for (std::size_t f = 0; f < sum.z.size(); ++f) sum.z[f] += grad.z[f];
    const dc::FlowProjection pr = dc::project_fluxes(g, sum);
    const double scale = max_flux(sum);
    EXPECT_LT(max_diff(pr.flux, sol), 1e-12 * scale) << "geometry " << static_cast<int>(geom);
    // The removed part is the gradient, orthogonal to the kept one.
    EXPECT_NEAR(pr.norm_removed, dc::flux_norm(g, grad), 1e-10 * pr.norm_original);
    EXPECT_NEAR(pr.removed_fraction, dc::flux_norm(g, grad) / dc::flux_norm(g, sum), 1e-10);
    EXPECT_NEAR(pr.norm_original * pr.norm_original,
                dc::flux_norm(g, sol) * dc::flux_norm(g, sol) + pr.norm_removed * pr.norm_removed,
                1e-10 * pr.norm_original * pr.norm_original);
    EXPECT_GT(pr.divergence_before, 1e-3);
  }
}

TEST(FlowProjection, LeavesZeroDivergenceAndKeepsADivergenceFreeField) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const dc::Geometry geom : {dc::Geometry::planar, dc::Geometry::axisymmetric}) {
    const dc::Grid2D g = make_grid(geom, 20, 12);
    // A noisy cell field with flow through the walls (what a binned DEM field looks like).
    const auto n = static_cast<std::size_t>(g.nx * g.nz);
    std::vector<double> ux(n), uz(n);
    for (std::size_t c = 0; c < n; ++c) {
      ux[c] = 0.01 + 0.003 * noise(rng);
      uz[c] = -0.002 + 0.003 * noise(rng);
    }
    const dc::FlowProjection pr = dc::project_flow(g, ux, uz);
    const double scale = max_flux(dc::face_fluxes(g, ux, uz));
    EXPECT_GT(pr.removed_fraction, 0.1);
    EXPECT_LT(pr.removed_fraction, 1.0);
    EXPECT_LT(max_abs(dc::discrete_divergence(g, pr.flux)), 1e-12 * scale);
    EXPECT_LT(pr.divergence_after, 1e-12);
    // The model built on the streamfunction carries these fluxes, none through the walls (wall
    // faces are absent), and its cells have zero net outflow of the mean flow.
    dc::Fields2D f;
    f.sigma_k.assign(n, 1.0);
    f.rho.assign(n, 1500.0);
    f.ux = ux;
    f.uz = uz;
    const dc::FlowProjection pf = dc::project_fields_flow(g, f);
    EXPECT_TRUE(f.ux.empty());
    dc::Model2DParams p;
    p.diffusivity = 1e-5;
    const dc::Model2D m(g, f, p);
    std::vector<double> net(n, 0.0);
    std::size_t ix = 0, iz = 0;
    for (const dc::Face& face : m.system().faces) {
      net[static_cast<std::size_t>(face.left)] += face.vel;
      net[static_cast<std::size_t>(face.right)] -= face.vel;
      const bool x_face = face.right == face.left + 1;
      const double want = x_face ? pf.flux.x[ix++] : pf.flux.z[iz++];
      EXPECT_NEAR(face.vel, want, 1e-13 * scale);
    }
    EXPECT_EQ(ix, pf.flux.x.size());
    EXPECT_EQ(iz, pf.flux.z.size());
    EXPECT_LT(max_abs(net), 1e-12 * scale);
    // Corner streamfunction: zero on all four walls (no normal wall flux).
    const int cx = g.nx + 1;
    double wall = 0.0;
    for (int k = 0; k <= g.nz; ++k)
      for (int i = 0; i <= g.nx; ++i)
        if (i == 0 || i == g.nx || k == 0 || k == g.nz)
          wall = std::max(wall, std::abs(f.streamfunction[static_cast<std::size_t>(k * cx + i)]));
    EXPECT_LT(wall, 1e-12 * scale);
    // Projecting again changes nothing; a divergence-free field is kept as it is.
    const dc::FlowProjection again = dc::project_fluxes(g, pr.flux);
    EXPECT_LT(max_diff(again.flux, pr.flux), 1e-13 * scale);
    EXPECT_LT(again.removed_fraction, 1e-12);
    const dc::FaceFluxes2D sol = solenoidal(g, rng, 1e-5);
    const dc::FlowProjection keep = dc::project_fluxes(g, sol);
    EXPECT_LT(max_diff(keep.flux, sol), 1e-13 * max_flux(sol));
    EXPECT_LT(keep.removed_fraction, 1e-12);
  }
  // A zero field stays zero; one cell has nothing to project.
  const dc::Grid2D g = make_grid(dc::Geometry::planar, 5, 3);
  const std::vector<double> zero(15, 0.0);
  const dc::FlowProjection z = dc::project_flow(g, zero, zero);
  EXPECT_EQ(z.removed_fraction, 0.0);
  EXPECT_EQ(max_abs(z.streamfunction), 0.0);
  const dc::FlowProjection one = dc::project_flow(make_grid(dc::Geometry::planar, 1, 1), {1.0}, {2.0});
  EXPECT_EQ(one.removed_fraction, 0.0);
}

TEST(FlowProjection, ModelWithAProjectedNoisyFlowConservesMassAndStaysBounded) {
  // A DEM-like noisy flow (a compacting bed: net downward flow, noise of the size of the mean):
  // projected, it carries φ without creating or destroying the large species.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const dc::Geometry geom : {dc::Geometry::planar, dc::Geometry::axisymmetric}) {
    dc::Grid2D g = make_grid(geom, 16, 10);
    if (geom == dc::Geometry::axisymmetric) g.x_min = 0.01, g.x_max = 0.07;
    const auto n = static_cast<std::size_t>(g.nx * g.nz);
    const double dx = (g.x_max - g.x_min) / g.nx;
    dc::Fields2D f;
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        const double y = g.x_min + (i + 0.5) * dx - 0.5 * (g.x_min + g.x_max);
        f.sigma_k.push_back(5.0 * std::exp(60.0 * std::abs(y)));
        f.rho.push_back(1500.0 * (1.0 + 0.05 * noise(rng)));
        f.ux.push_back(0.02 * std::sin(std::numbers::pi * (i + 0.5) / g.nx) + 0.01 * noise(rng));
        f.uz.push_back(-0.005 + 0.01 * noise(rng));
      }
    const dc::FlowProjection pr = dc::project_fields_flow(g, f);
    EXPECT_GT(pr.removed_fraction, 0.1);
    dc::Model2DParams p;
    p.diffusivity = 1e-5;
    p.q = 3.0 * 1e-5 * 1500.0 / 5.0;
    p.gravity_speed = dc::gray_thornton_speed(9.81, 0.4, 2000.0);
    const dc::Model2D m(g, f, p);
    std::vector<double> phi0(n);
    for (std::size_t c = 0; c < n; ++c) phi0[c] = 0.5 + 0.4 * std::sin(0.7 * static_cast<double>(c));
    dc::IntegratorOptions opt;
    opt.dt_max = 0.02;
    dc::Integrator integ(m.system(), phi0, opt);
    const double m0 = dc::total_mass(m.system(), integ.phi());
    for (double t = 0.5; t <= 3.0 + 1e-12; t += 0.5) {
      integ.advance_to(t);
      EXPECT_NEAR(dc::total_mass(m.system(), integ.phi()), m0, 1e-12 * m0);
      for (const double v : integ.phi()) {
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 1.0);
      }
    }
  }
}
