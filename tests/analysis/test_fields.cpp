// Fields [3.16]–[3.22] on configurations with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "demix/analysis/profiles.hpp"
#include "demix/core/error.hpp"

using demix::Vec3;
using namespace demix::analysis;

namespace {

constexpr double kPi = std::numbers::pi;

void add(Frame& f, std::int64_t id, int species, double r, const Vec3& x, const Vec3& v, const Vec3& w = {}) {
  f.id.push_back(id);
  f.species.push_back(species);
  f.motion.push_back(-1);
  f.radius.push_back(r);
  f.pos.push_back(x);
  f.vel.push_back(v);
  f.omega.push_back(w);
}

}  // namespace

// A simple cubic lattice (spacing a, periodic box of 6 × 6 × 6 cells) of two species on
// alternating x-planes, each moving uniformly and spinning uniformly. Slabs of width a along y
// at any offset hold exactly one lattice plane's worth of volume: f_s = V_s/(2a³) [3.16],
// the velocities are the species' own [3.17], all fluctuations vanish [3.18], and the mixture
// and fluxes follow [3.20]–[3.22].
TEST(Fields, UniformLatticeExact) {
  const double a = 3.2e-3, rA = 1.0e-3, rB = 1.5e-3;
  const Vec3 UA{0.1, -0.02, 0.3}, UB{-0.05, 0.04, 0.7}, W{5, -3, 2};
  Dataset d;
  d.species_names = {"small", "large"};
  for (int frame = 0; frame < 2; ++frame) {
    Frame f;
    f.time = 0.1 * frame;
    std::int64_t id = 0;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 6; ++k) {
          const int s = i % 2;
          add(f, id++, s, s ? rB : rA, {(i + 0.5) * a, (j + 0.5) * a + 0.3e-3 * frame, (k + 0.5) * a}, s ? UB : UA, W);
        }
    d.frames.push_back(f);
  }
  ProfileOptions o;
  o.bins.axis = Axis::y;
  o.bins.n = 4;
  o.bins.lo = 0.37e-3;  // an arbitrary offset: every bin cuts spheres
  o.bins.hi = o.bins.lo + 4 * a;
  o.bins.periodic = true;
  o.bins.period_lo = 0.0;
  o.bins.period = 6 * a;
  o.bins.extent = 36 * a * a;
  const Profiles p = compute_profiles(d, o);
  ASSERT_EQ(p.species.size(), 2u);
  const double VA = 4.0 / 3.0 * kPi * rA * rA * rA, VB = 4.0 / 3.0 * kPi * rB * rB * rB;
  const double fA = VA / (2 * a * a * a), fB = VB / (2 * a * a * a), fm = fA + fB;
  for (int k = 0; k < 4; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    EXPECT_NEAR(p.species[0].f[kk], fA, 1e-13);
    EXPECT_NEAR(p.species[1].f[kk], fB, 1e-13);
    EXPECT_NEAR(p.mix.f[kk], fm, 1e-13);
    EXPECT_NEAR(p.species[1].phi[kk], fB / fm, 1e-13);
    for (int c = 0; c < 3; ++c) {
      const auto cc = static_cast<std::size_t>(c);
      EXPECT_NEAR(p.species[0].vel[kk][cc], UA[c], 1e-15);
      EXPECT_NEAR(p.species[1].vel[kk][cc], UB[c], 1e-15);
      const double um = (fA * UA[c] + fB * UB[c]) / fm;  // [3.21]
      EXPECT_NEAR(p.mix.vel[kk][cc], um, 1e-14);
      EXPECT_NEAR(p.species[0].flux[kk][cc], fA * (UA[c] - um), 1e-14);  // [3.22]
      EXPECT_NEAR(p.species[0].flux[kk][cc] + p.species[1].flux[kk][cc], 0.0, 1e-14);
    }
    for (int c = 0; c < 6; ++c) {
      EXPECT_NEAR(p.mix.corr[kk][static_cast<std::size_t>(c)], 0.0, 1e-28);
      EXPECT_NEAR(p.species[1].corr[kk][static_cast<std::size_t>(c)], 0.0, 1e-28);
    }
    EXPECT_NEAR(p.mix.T[kk], 0.0, 1e-28);
  }
}

// Gaussian velocities with a known covariance C about a known mean: T = tr C / 3 [3.19] and the
// six correlations [3.18] within their sampling error; and exactly the volume-weighted sample
// covariance of the same particles, computed here directly.
TEST(Fields, RandomVelocityFieldKnownCorrelations) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // C = L Lᵀ with L lower triangular (m²/s²).
  const double L[3][3] = {{0.02, 0, 0}, {0.005, 0.01, 0}, {-0.004, 0.003, 0.015}};
  double C[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) C[i][j] += L[i][k] * L[j][k];
  const Vec3 mean{0.0, 0.0, 0.4};
  Dataset d;
  d.species_names = {"a"};
  Frame f;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double z[3] = {g(rng), g(rng), g(rng)};
    Vec3 v = mean;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) v[r] += L[r][c] * z[c];
    // Inside the single bin y in [0, 1) with varied radii, so that the weights V_ij differ.
    add(f, i, 0, 1e-3 * (0.8 + 0.4 * u(rng)), {u(rng), 0.01 + 0.98 * u(rng), u(rng)}, v);
  }
  d.frames.push_back(f);
  ProfileOptions o;
  o.bins.axis = Axis::y;
  o.bins.n = 1;
  o.bins.lo = 0.0;
  o.bins.hi = 1.0;
  const Profiles p = compute_profiles(d, o);
  const auto& q = p.species[0].corr[0];
  const int idx[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  // Direct weighted sample covariance.
  double sw = 0;
  Vec3 m{};
  for (int i = 0; i < n; ++i) {
    const double w = std::pow(f.radius[static_cast<std::size_t>(i)], 3);
    sw += w;
    m += w * f.vel[static_cast<std::size_t>(i)];
  }
  m = m / sw;
  for (int c = 0; c < 6; ++c) {
    const int r = idx[c][0], s = idx[c][1];
    double direct = 0;
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      direct += std::pow(f.radius[ii], 3) * (f.vel[ii][r] - m[r]) * (f.vel[ii][s] - m[s]);
    }
    direct /= sw;
    EXPECT_NEAR(q[static_cast<std::size_t>(c)], direct, 1e-12 * std::fabs(C[r][r]));
    const double se = std::sqrt((C[r][r] * C[s][s] + C[r][s] * C[r][s]) / n);
    EXPECT_NEAR(q[static_cast<std::size_t>(c)], C[r][s], 5 * se) << "component " << c;
  }
  const double T = (C[0][0] + C[1][1] + C[2][2]) / 3;
  EXPECT_NEAR(p.species[0].T[0], T, 5 * std::sqrt(2.0 / n) * T);
  EXPECT_NEAR(p.species[0].vel[0][2], 0.4, 5 * 0.015 / std::sqrt(n));
}

// Prescribed particles are left out by default and counted with include_fixed; a time window
// selects frames; an empty window is an InputError.
TEST(Fields, FixedParticlesAndTimeWindow) {
  Dataset d;
  d.species_names = {"a", "rough"};
  for (int k = 0; k < 3; ++k) {
    Frame f;
    f.time = k;
    add(f, 0, 0, 1e-3, {0, 0.5, 0}, {static_cast<double>(k), 0, 0});
    add(f, 1, 1, 1e-3, {0, 0.5, 0}, {0, 0, 0});
    f.motion[1] = 0;
    d.frames.push_back(f);
  }
  ProfileOptions o;
  o.bins.n = 1;
  o.bins.lo = 0;
  o.bins.hi = 1;
  o.t_from = 1;
  o.t_to = 2;
  Profiles p = compute_profiles(d, o);
  EXPECT_EQ(p.frames, 2);
  ASSERT_EQ(p.species.size(), 1u);
  EXPECT_DOUBLE_EQ(p.species[0].vel[0][0], 1.5);
  o.include_fixed = true;
  p = compute_profiles(d, o);
  ASSERT_EQ(p.species.size(), 2u);
  EXPECT_DOUBLE_EQ(p.mix.vel[0][0], 0.75);
  o.t_from = 5;
  o.t_to = 6;
  EXPECT_THROW(compute_profiles(d, o), demix::InputError);
}

// Shells and r–z cells carry the polar means ū_r, ū_θ: particles scattered in an annulus and
// moving purely radially at speed c give ū_r = c and ū_θ = 0 in every cell; in rigid rotation at Ω
// about the axis, ū_r = 0 and ū_θ/Ω lies within the cell's radii.
TEST(Fields, PolarMeansOnRzCells) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> rr(0.06, 0.10), th(0.0, 0.3), zz(0.002, 0.018);
  const double c = 0.03, omega = 0.7;
  for (const bool rotating : {false, true}) {
    Dataset d;
    d.species_names = {"a"};
    d.box.known = true;
    Frame f;
    for (int k = 0; k < 3000; ++k) {
      const double r = rr(rng), t = th(rng);
      const Vec3 x{r * std::cos(t), r * std::sin(t), zz(rng)};
      const Vec3 radial{std::cos(t), std::sin(t), 0.0};
      const Vec3 v = rotating ? Vec3{-omega * x.y, omega * x.x, 0.0} : c * radial;
      add(f, k, 0, 1e-3, x, v);
    }
    d.frames.push_back(f);
    ProfileOptions o;
    o.bins.axis = Axis::r;
    o.bins.n = 4;
    o.bins.lo = 0.06;
    o.bins.hi = 0.10;
    o.bins.n2 = 2;
    o.bins.axis2 = Axis::z;
    o.bins.lo2 = 0.0;
    o.bins.hi2 = 0.02;
    o.bins.extent = 0.02;
    const Profiles p = compute_profiles(d, o);
    const std::vector<double>* ur = nullptr;
    const std::vector<double>* ut = nullptr;
    for (const auto& [name, col] : p.extra) {
      if (name == "u_r") ur = &col;
      if (name == "u_theta") ut = &col;
    }
    ASSERT_TRUE(ur && ut);
    ASSERT_EQ(ur->size(), 8u);
    for (std::size_t k = 0; k < 8; ++k) {
      if (rotating) {
        EXPECT_NEAR((*ur)[k], 0.0, 1e-15) << k;
        const double r_lo = o.bins.edge(static_cast<int>(k / 2)) - 1e-3,
                     r_hi = o.bins.edge(static_cast<int>(k / 2) + 1) + 1e-3;
        EXPECT_GT((*ut)[k], omega * r_lo) << k;
        EXPECT_LT((*ut)[k], omega * r_hi) << k;
      } else {
        EXPECT_NEAR((*ur)[k], c, 1e-15) << k;
        EXPECT_NEAR((*ut)[k], 0.0, 1e-15) << k;
      }
    }
  }
}
