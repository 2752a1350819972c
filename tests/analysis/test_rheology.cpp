// Kernel coarse-graining of the contact stress (SPEC §3.2 note, Weinhart et al.), the rheology
// columns I = γ̇ d̄ / sqrt(P/ρ_m) [1.1] and μ = |τ|/P [1.3], and the momentum-balance columns
// d(σ^c + σ^k)_ab/da, on lattices with contact forces of known stress [6.23].
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "demix/analysis/profiles.hpp"
#include "demix/core/error.hpp"

using demix::Vec3;
using namespace demix::analysis;

namespace {

constexpr double a = 2e-3;  // lattice spacing = particle diameter, m
constexpr int NX = 4, NY = 10, NZ = 4;

/// A simple cubic lattice of touching spheres (periodic in x and z, NY planes in y) with bonds to
/// the +x, +z neighbours carrying a normal force Nxz and to the +y neighbour a normal force
/// Ny(y of the bond's middle) and a tangential force T along −x on the lower particle; every
/// particle moves at u = γ̇ y along x.
Dataset lattice(double Nxz, const std::function<double(double)>& Ny, double T, double gdot) {
  Dataset d;
  d.species_names = {"g"};
  d.box.known = true;
  d.box.lo = {0, 0, 0};
  d.box.hi = {NX * a, NY * a, NZ * a};
  Frame f;
  auto id = [](int i, int j, int k) { return static_cast<std::int64_t>((i * NY + j) * NZ + k); };
  for (int i = 0; i < NX; ++i)
    for (int j = 0; j < NY; ++j)
      for (int k = 0; k < NZ; ++k) {
        const Vec3 x{(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a};
        f.id.push_back(id(i, j, k));
        f.species.push_back(0);
        f.motion.push_back(-1);
        f.radius.push_back(0.5 * a);
        f.pos.push_back(x);
        f.vel.push_back({gdot * x.y, 0, 0});
        f.omega.push_back({});
        auto bond = [&](std::int64_t other, const Vec3& l, const Vec3& F) {
          Contact c;
          c.id_i = id(i, j, k);
          c.id_j = other;
          c.force = F;
          c.branch = l;
          c.point = x + l * 0.5;
          f.contacts.push_back(c);
        };
        bond(id((i + 1) % NX, j, k), {a, 0, 0}, {-Nxz, 0, 0});
        bond(id(i, j, (k + 1) % NZ), {0, 0, a}, {0, 0, -Nxz});
        if (j + 1 < NY) bond(id(i, j + 1, k), {0, a, 0}, {-T, -Ny((j + 1) * a), 0});
      }
  f.has_contacts = true;
  d.frames.push_back(f);
  return d;
}

/// n slabs along y of width a from lo, the box's x–z cross-section.
ProfileOptions ybins(int n, double lo, StressMethod m, double W = 0.0) {
  ProfileOptions o;
  o.bins.axis = Axis::y;
  o.bins.n = n;
  o.bins.lo = lo;
  o.bins.hi = lo + n * a;
  o.bins.extent = NX * NZ * a * a;
  o.method = m;
  o.kernel_width = W;
  return o;
}

const std::vector<double>& extra(const Profiles& p, const std::string& name) {
  for (const auto& [n, v] : p.extra)
    if (n == name) return v;
  throw std::runtime_error("no column " + name);
}

}  // namespace

TEST(Kernel, BelowIsTheSmearedSegment) {
  // ∫₀¹ Φ((e − s0 − t ds)/W) dt against a midpoint sum; limits and the point segment.
  const double W = 0.7e-3;
  for (double ds : {0.0, 1e-12, 0.3e-3, -2.1e-3})
    for (double e : {-3e-3, -0.4e-3, 0.0, 0.5e-3, 2.5e-3}) {
      const int N = 20000;
      double ref = 0.0;
      for (int i = 0; i < N; ++i) ref += 0.5 * std::erfc(-(e - 0.1e-3 - (i + 0.5) / N * ds) / W / std::sqrt(2.0)) / N;
      EXPECT_NEAR(kernel_below(e, 0.1e-3, ds, W), ref, 1e-9) << ds << " " << e;
    }
  EXPECT_NEAR(kernel_below(1.0, 0.0, 1e-3, W), 1.0, 1e-15);
  EXPECT_NEAR(kernel_below(-1.0, 0.0, 1e-3, W), 0.0, 1e-15);
}

TEST(Kernel, IntegralIsTheTotal) {
  // The kernel's bin stresses times their volumes add up to the total −Σ F ⊗ l [6.23], as do
  // branch's and point's: a non-periodic range that covers the lattice with 8 W to spare, and
  // (periodic along y) one period.
  const auto Ny = [](double y) { return 0.02 + 3.0 * y; };
  const Dataset d = lattice(0.01, Ny, 0.004, 0.0);
  double total_yy = 0.0, total_xy = 0.0;
  for (const Contact& c : d.frames[0].contacts) {
    total_yy += -c.force.y * c.branch.y;
    total_xy += -0.5 * (c.force.x * c.branch.y + c.force.y * c.branch.x);
  }
  const double W = 0.9e-3;
  for (StressMethod m : {StressMethod::kernel, StressMethod::branch, StressMethod::point}) {
    ProfileOptions o = ybins(NY + 12, -6 * a + 0.37e-3, m, m == StressMethod::kernel ? W : 0.0);
    const Profiles p = compute_profiles(d, o);
    double yy = 0.0, xy = 0.0;
    for (int k = 0; k < o.bins.n; ++k) {
      yy += p.mix.sigma_c[static_cast<std::size_t>(k)][1] * o.bins.volume(k);
      xy += p.mix.sigma_c[static_cast<std::size_t>(k)][3] * o.bins.volume(k);
    }
    EXPECT_NEAR(yy, total_yy, 1e-12 * std::fabs(total_yy)) << static_cast<int>(m);
    EXPECT_NEAR(xy, total_xy, 1e-12 * std::fabs(total_xy)) << static_cast<int>(m);
  }
  // Periodic along y (one period, an arbitrary offset): the kernel wraps.
  ProfileOptions o = ybins(5, 0.41e-3, StressMethod::kernel, 3 * a);
  o.bins.hi = o.bins.lo + NY * a;
  o.bins.periodic = true;
  o.bins.period = NY * a;
  const Profiles p = compute_profiles(d, o);
  double yy = 0.0;
  for (int k = 0; k < 5; ++k) yy += p.mix.sigma_c[static_cast<std::size_t>(k)][1] * o.bins.volume(k);
  EXPECT_NEAR(yy, total_yy, 1e-12 * std::fabs(total_yy));
}

TEST(Kernel, KernelBranchPointAgreeInTheBulk) {
  // Uniform forces: σ_xx = σ_zz = N/a², σ_yy = Ny/a², σ_xy = T/(2a²) in every bulk bin, for all
  // three methods (bins of width a, offset a/4 so that no contact point is on a bin face).
  const double N = 0.01, Nyy = 0.017, T = 0.004;
  const Dataset d = lattice(
      N, [=](double) { return Nyy; }, T, 0.0);
  const double W = 0.3 * a;
  for (StressMethod m : {StressMethod::kernel, StressMethod::branch, StressMethod::point}) {
    // Bulk: bins 8 W and more from the lattice's first and last bonds (y = a/2 … 9.5 a).
    const Profiles p = compute_profiles(d, ybins(4, 3.25 * a, m, m == StressMethod::kernel ? W : 0.0));
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(p.mix.sigma_c[k][0], N / (a * a), 1e-10 * N / (a * a)) << static_cast<int>(m) << " " << k;
      EXPECT_NEAR(p.mix.sigma_c[k][1], Nyy / (a * a), 1e-10 * N / (a * a)) << static_cast<int>(m) << " " << k;
      EXPECT_NEAR(p.mix.sigma_c[k][2], N / (a * a), 1e-10 * N / (a * a)) << static_cast<int>(m) << " " << k;
      EXPECT_NEAR(p.mix.sigma_c[k][3], T / (2 * a * a), 1e-10 * N / (a * a)) << static_cast<int>(m) << " " << k;
    }
  }
  // A wide kernel is not the bulk value at the lattice's end (the test can fail).
  const Profiles e = compute_profiles(d, ybins(1, 0.0, StressMethod::kernel, 1.5 * a));
  EXPECT_LT(e.mix.sigma_c[0][1], 0.9 * Nyy / (a * a));
}

TEST(Rheology, UniformShearGivesTheKnownInertialNumber) {
  // u = γ̇ y along x: shear_rate = γ̇, P = (σ_xx + σ_yy + σ_zz)/3 = N/a² (one lattice plane per
  // bin: no velocity fluctuation, σ^k = 0), τ = σ_yx = T/(2a²), μ = T/(2N) [1.3], d̄ = a,
  // I = γ̇ a / sqrt(P/ρ_m) [1.1].
  const double N = 0.01, T = 0.003, gdot = 5.0, rho = 2520.0;
  const Dataset d = lattice(
      N, [=](double) { return N; }, T, gdot);
  ProfileOptions o = ybins(6, 2 * a, StressMethod::branch);
  o.flow_axis = 0;
  o.density = rho;
  const Profiles p = compute_profiles(d, o);
  const double P = N / (a * a), I = gdot * a / std::sqrt(P / rho);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(extra(p, "shear_rate")[k], gdot, 1e-12 * gdot) << k;
    EXPECT_NEAR(extra(p, "pressure")[k], P, 1e-12 * P) << k;
    EXPECT_NEAR(extra(p, "tau")[k], T / (2 * a * a), 1e-12 * P) << k;
    EXPECT_NEAR(extra(p, "mu")[k], T / (2 * N), 1e-12) << k;
    EXPECT_NEAR(extra(p, "d_mean")[k], a, 1e-15) << k;
    EXPECT_NEAR(extra(p, "I")[k], I, 1e-12 * I) << k;
  }
  std::printf("uniform shear: I = %.6g (expected %.6g), mu = %.6g (expected %.6g)\n", extra(p, "I")[2], I,
              extra(p, "mu")[2], T / (2 * N));
  // The flow direction must differ from the binned axis; contacts are needed.
  o.flow_axis = 1;
  EXPECT_THROW(compute_profiles(d, o), demix::InputError);
  Dataset nc = d;
  nc.frames[0].has_contacts = false;
  o.flow_axis = 0;
  EXPECT_THROW(compute_profiles(nc, o), demix::InputError);
}

// Height layers (--z-range with --flow, Figs 4.11, 4.14c): the lattice sheared at γ̇₁ in its lower
// half (z < 2a) and at γ̇₂ above; restricted to each half, the slabs give that half's shear rate,
// the pressure of the uniform lattice (the z bonds that cross a layer's faces count with their
// part inside it, periodic in z) and its inertial number; over the whole height, the mean rate.
TEST(Rheology, HeightLayersGiveEachLayersShearRate) {
  const double N = 0.01, T = 0.003, g1 = 2.0, g2 = 7.0, rho = 2520.0;
  Dataset d = lattice(
      N, [=](double) { return N; }, T, 0.0);
  Frame& f = d.frames[0];
  for (std::size_t i = 0; i < f.size(); ++i) f.vel[i] = {(f.pos[i].z < 2 * a ? g1 : g2) * f.pos[i].y, 0, 0};
  ProfileOptions o = ybins(6, 2 * a, StressMethod::branch);
  o.flow_axis = 0;
  o.density = rho;
  const double P = N / (a * a);
  for (const auto& [z0, gdot] : std::vector<std::pair<double, double>>{{0.0, g1}, {2 * a, g2}}) {
    ProfileOptions layer = o;
    layer.bins.n2 = 1;
    layer.bins.axis2 = Axis::z;
    layer.bins.lo2 = z0;
    layer.bins.hi2 = z0 + 2 * a;
    layer.bins.restrict_only = true;
    layer.bins.periodic2 = true;
    layer.bins.period2 = NZ * a;
    layer.bins.extent = NX * a;  // V = w_y × (HI − LO) × the box length along x
    const Profiles p = compute_profiles(d, layer);
    for (std::size_t k = 0; k < 6; ++k) {
      EXPECT_NEAR(extra(p, "shear_rate")[k], gdot, 1e-12 * gdot) << z0 << " " << k;
      EXPECT_NEAR(extra(p, "pressure")[k], P, 1e-12 * P) << z0 << " " << k;
      EXPECT_NEAR(extra(p, "I")[k], gdot * a / std::sqrt(P / rho), 1e-9) << z0 << " " << k;
    }
  }
  const Profiles all = compute_profiles(d, o);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(extra(all, "shear_rate")[k], 0.5 * (g1 + g2), 1e-12) << k;
}

TEST(Balance, UniformStateIsBalancedAndAGradientIsMeasured) {
  // Uniform: d(σ^c + σ^k)_y·/dy = 0. Ny linear in y (slope g per m): dσ_yy/dy = g/a².
  const Dataset u = lattice(
      0.01, [](double) { return 0.02; }, 0.004, 0.0);
  ProfileOptions o = ybins(6, 2 * a, StressMethod::branch);
  o.balance = true;
  const Profiles p = compute_profiles(u, o);
  const double scale = 0.02 / (a * a) / a;  // σ_yy / a
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_LT(std::fabs(extra(p, "dsigma_yy_dy")[k]), 1e-9 * scale) << k;
    EXPECT_LT(std::fabs(extra(p, "dsigma_yx_dy")[k]), 1e-9 * scale) << k;
    EXPECT_LT(std::fabs(extra(p, "dsigma_yz_dy")[k]), 1e-9 * scale) << k;
  }
  const double g = 4.0;  // N/m
  const Dataset l = lattice(
      0.01, [=](double y) { return 0.02 + g * y; }, 0.004, 0.0);
  const Profiles q = compute_profiles(l, o);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(extra(q, "dsigma_yy_dy")[k], g / (a * a), 1e-9 * g / (a * a)) << k;
}

// The full momentum balance (Fig 6.4): a static lattice whose y bonds grow linearly in y (dσ^c_yy/dy
// = g/a²) is balanced by a gravity g_y = (g/a²)/(ρ_m f) of the lattice's solids fraction f = π/6:
// the residual vanishes; with no gravity the residual is the unbalanced dσ^c_yy/dy. Two frames in
// which every particle moves at +V and then −V along x have no velocity fluctuation in either
// frame (σ^k = 0) and no mean flow, but ⟨ρ u u⟩ = ρ_m f V²: all of it is the correlation flux
// (uniform here, so its derivative is 0 in the interior); a second frame at rest one second later
// gives ∂_t(ρ u) = −ρ_m f V.
TEST(Balance, TheFullMomentumBalanceClosesAndNamesEachTerm) {
  const double g = 4.0, rho = 2520.0, f = std::numbers::pi / 6.0;
  const Dataset l = lattice(
      0.01, [=](double y) { return 0.02 + g * y; }, 0.0, 0.0);
  ProfileOptions o = ybins(6, 2 * a, StressMethod::branch);
  o.balance = true;
  o.density = rho;
  o.gravity = {0.0, g / (a * a) / (rho * f), 0.0};
  const Profiles p = compute_profiles(l, o);
  const double scale = g / (a * a);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(extra(p, "dsigma_c_yy_dy")[k], scale, 1e-9 * scale) << k;
    EXPECT_NEAR(extra(p, "body_y")[k], scale, 1e-9 * scale) << k;
    EXPECT_LT(std::fabs(extra(p, "balance_residual_y")[k]), 1e-9 * scale) << k;
    EXPECT_EQ(extra(p, "dsigma_k_yy_dy")[k], 0.0) << k;
    EXPECT_EQ(extra(p, "dmomentum_y_dt")[k], 0.0) << k;
  }
  o.gravity = {0.0, 0.0, 0.0};
  const Profiles q = compute_profiles(l, o);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(extra(q, "balance_residual_y")[k], scale, 1e-9 * scale) << k;

  // Density–velocity correlation in time, and the time derivative: every particle moves along y at
  // +V(y) in the first frame and at −V(y) in the second, one second later, V = V0 (1 + y/L).
  const double V0 = 0.3, L = 0.01;
  Dataset two = lattice(
      0.01, [](double) { return 0.01; }, 0.0, 0.0);
  Frame back = two.frames[0];
  for (std::size_t i = 0; i < back.size(); ++i) {
    const double V = V0 * (1.0 + back.pos[i].y / L);
    two.frames[0].vel[i] = {0, V, 0};
    back.vel[i] = {0, -V, 0};
  }
  back.time = 1.0;
  two.frames.push_back(back);
  ProfileOptions ob = ybins(6, 2 * a, StressMethod::branch);
  ob.balance = true;
  ob.density = rho;
  const Profiles c = compute_profiles(two, ob);
  for (std::size_t k = 0; k < 6; ++k) {
    const double y = c.center[k], V = V0 * (1.0 + y / L);
    EXPECT_NEAR(c.mix.sigma_k[k][1], 0.0, 1e-12) << k;  // no fluctuation within a frame
    EXPECT_NEAR(c.mix.vel[k][1], 0.0, 1e-15) << k;      // no mean flow
    EXPECT_NEAR(extra(c, "dflux_mean_yy_dy")[k], 0.0, 1e-12) << k;
    EXPECT_NEAR(extra(c, "dmomentum_y_dt")[k], -2.0 * rho * f * V, 1e-9 * rho * V) << k;
    if (k == 0 || k == 5) continue;  // one-sided differences at the ends
    // ∂_y ⟨ρ v v⟩ = ∂_y (ρ_m f V²) = 2 ρ_m f V V0/L: all of it in the correlation flux.
    EXPECT_NEAR(extra(c, "dflux_corr_yy_dy")[k], 2.0 * rho * f * V * V0 / L, 1e-9 * rho * V0 * V0 / L) << k;
  }
}

namespace {

/// Rings of M small spheres at the centres r_k of 5 shells (2 mm wide from 10 mm) about the z axis,
/// all moving azimuthally at u_θ(r); radial bonds between neighbouring rings at the same angle with
/// a normal force N and a tangential force T (on the inner particle: −N r̂ − T θ̂).
Dataset rings(const std::function<double(double)>& utheta, double N, double T) {
  constexpr int M = 60;
  Dataset d;
  d.species_names = {"g"};
  Frame f;
  for (int k = 0; k < 5; ++k)
    for (int m = 0; m < M; ++m) {
      const double r = 0.011 + 0.002 * k, phi = 2 * std::numbers::pi * m / M;
      const Vec3 rh{std::cos(phi), std::sin(phi), 0}, th{-std::sin(phi), std::cos(phi), 0};
      f.id.push_back(k * M + m);
      f.species.push_back(0);
      f.motion.push_back(-1);
      f.radius.push_back(0.4e-3);
      f.pos.push_back(rh * r);
      f.vel.push_back(th * utheta(r));
      f.omega.push_back({});
      if (k < 4) {
        Contact c;
        c.id_i = k * M + m;
        c.id_j = (k + 1) * M + m;
        c.force = rh * (-N) + th * (-T);
        c.branch = rh * 0.002;
        c.point = rh * (r + 0.001);
        f.contacts.push_back(c);
      }
    }
  f.has_contacts = true;
  d.frames.push_back(f);
  return d;
}

ProfileOptions shells() {
  ProfileOptions o;
  o.bins.axis = Axis::r;
  o.bins.n = 5;
  o.bins.lo = 0.010;
  o.bins.hi = 0.020;
  o.bins.extent = 0.01;
  o.flow_axis = 3;
  return o;
}

}  // namespace

TEST(Rheology, AzimuthalShearInShells) {
  // γ̇ = |dū_θ/dr − ū_θ/r| (SPEC §3.3): a rigid rotation ū_θ = Ω r has none, ū_θ = C has C/r.
  // τ = σ_rθ = M T L / (2 V_shell) and P = M N L / (3 V_shell) in the inner shells (half of each
  // bond on either side of the shell face), the kinetic part 0 about the polar means.
  const double Om = 0.7, C = 0.01, N = 0.02, T = 0.005, L = 0.002;
  const Profiles rigid = compute_profiles(rings([=](double r) { return Om * r; }, N, T), shells());
  const Profiles plug = compute_profiles(rings([=](double) { return C; }, N, T), shells());
  for (std::size_t k = 0; k < 5; ++k) {
    const double rc = 0.011 + 0.002 * static_cast<double>(k);
    EXPECT_NEAR(extra(rigid, "u_theta")[k], Om * rc, 1e-13) << k;
    EXPECT_NEAR(extra(rigid, "u_r")[k], 0.0, 1e-15) << k;
    EXPECT_LT(extra(rigid, "shear_rate")[k], 1e-11 * Om) << k;
    EXPECT_NEAR(extra(plug, "shear_rate")[k], C / rc, 1e-11 * C / rc) << k;
    if (k == 0 || k == 4) continue;  // the outer shells hold half the bonds
    const double V = std::numbers::pi * (std::pow(rc + 0.001, 2) - std::pow(rc - 0.001, 2)) * 0.01;
    EXPECT_NEAR(extra(plug, "tau")[k], 60 * T * L / (2 * V), 1e-9 * 60 * T * L / (2 * V)) << k;
    EXPECT_NEAR(extra(plug, "pressure")[k], 60 * N * L / (3 * V), 1e-9 * 60 * N * L / (3 * V)) << k;
    EXPECT_NEAR(extra(plug, "mu")[k], 1.5 * T / N, 1e-9) << k;
  }
  // Slab bins refuse θ; shells refuse x/y/z.
  ProfileOptions o = shells();
  o.bins.axis = Axis::y;
  EXPECT_THROW(compute_profiles(rings([](double) { return 0.0; }, N, T), o), demix::InputError);
  o = shells();
  o.flow_axis = 0;
  EXPECT_THROW(compute_profiles(rings([](double) { return 0.0; }, N, T), o), demix::InputError);
}
