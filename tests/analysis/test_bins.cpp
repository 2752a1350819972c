// Partial volumes of spheres in slab and shell bins [3.16]: sums, closed forms, Monte Carlo.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "demix/analysis/bins.hpp"

using demix::Vec3;
using namespace demix::analysis;

namespace {

constexpr double kPi = std::numbers::pi;
double sphere_volume(double R) { return 4.0 / 3.0 * kPi * R * R * R; }

double sum_parts(const Bins& b, const Vec3& c, double R) {
  std::vector<std::pair<int, double>> parts;
  b.sphere(c, R, parts);
  double s = 0.0;
  for (const auto& [k, v] : parts) {
    EXPECT_GE(k, 0);
    EXPECT_LT(k, b.n);
    EXPECT_GT(v, 0.0);
    s += v;
  }
  return s;
}

/// Monte Carlo fractions of the sphere volume in each bin, with their standard errors.
std::vector<double> monte_carlo(const Bins& b, const Vec3& c, double R, int samples, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> count(static_cast<std::size_t>(b.n), 0.0);
  int inside = 0;
  while (inside < samples) {
    const Vec3 d{u(rng), u(rng), u(rng)};
    if (demix::norm2(d) > 1.0) continue;
    ++inside;
    const int k = b.locate(c + R * d);
    if (k >= 0) count[static_cast<std::size_t>(k)] += 1.0;
  }
  for (double& x : count) x /= samples;
  return count;
}

void expect_mc_agrees(const Bins& b, const Vec3& c, double R, std::mt19937_64& rng) {
  const int n = 40000;
  const auto mc = monte_carlo(b, c, R, n, rng);
  std::vector<double> exact(static_cast<std::size_t>(b.n), 0.0);
  std::vector<std::pair<int, double>> parts;
  b.sphere(c, R, parts);
  for (const auto& [k, v] : parts) exact[static_cast<std::size_t>(k)] += v / sphere_volume(R);
  for (int k = 0; k < b.n; ++k) {
    const double p = exact[static_cast<std::size_t>(k)];
    const double sigma = std::sqrt(std::max(p * (1 - p), 1.0 / n) / n);
    EXPECT_NEAR(mc[static_cast<std::size_t>(k)], p, 5 * sigma) << "bin " << k;
  }
}

}  // namespace

TEST(PartialVolume, CapClosedForm) {
  const double R = 0.7;
  EXPECT_DOUBLE_EQ(sphere_below(R, -R), 0.0);
  EXPECT_DOUBLE_EQ(sphere_below(R, R), sphere_volume(R));
  EXPECT_NEAR(sphere_below(R, 0.0), 0.5 * sphere_volume(R), 1e-15);
  // Cap of height h: π h² (3R − h)/3.
  const double h = 0.2;
  EXPECT_NEAR(sphere_below(R, -R + h), kPi * h * h * (3 * R - h) / 3, 1e-15);
}

TEST(PartialVolume, ShellOnAxisClosedForm) {
  // Sphere centred on the axis: V_in(ρ) = 2πρ² sqrt(R²−ρ²) + 2 caps of height R − sqrt(R²−ρ²).
  const double R = 1.3e-3;
  for (double rho : {1e-5, 0.2e-3, 0.65e-3, 1.0e-3, 1.29e-3}) {
    const double s = std::sqrt(R * R - rho * rho), h = R - s;
    const double exact = 2 * kPi * rho * rho * s + 2 * kPi * h * h * (3 * R - h) / 3;
    EXPECT_NEAR(sphere_in_cylinder(R, 0.0, rho) / exact, 1.0, 1e-12) << rho;
  }
}

TEST(PartialVolume, ShellOffAxisAgainstIndependentQuadrature) {
  // Independent reference for centres off the axis: z = R sin θ removes the pole singularity,
  // the θ-range is cut where the slice circle touches the cylinder (a = |ρ − d|, a = ρ + d), and
  // each piece is mapped twice by t → (1 − cos πt)/2, which smooths the tangency singularities;
  // then a 4000-point midpoint rule per piece (its accuracy was checked against 30-digit mpmath quadrature on two of
  // these cases).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 40; ++t) {
    const double R = 1e-3 * (0.5 + u(rng));
    const double d = 3e-3 * u(rng);
    const double rho = std::max(1e-6, d + R * (2 * u(rng) - 1));
    std::vector<double> th{0.0, 0.5 * kPi};
    for (double a : {std::fabs(rho - d), rho + d}) {
      if (a < R) th.push_back(std::acos(a / R));
    }
    std::sort(th.begin(), th.end());
    double ref = 0.0;
    const int m = 4000;
    for (std::size_t p = 0; p + 1 < th.size(); ++p) {
      const double t0 = th[p], t1 = th[p + 1];
      for (int k = 0; k < m; ++k) {
        // The map applied twice: s → g(g(s)), g(s) = (1 − cos πs)/2.
        const double s0 = (k + 0.5) / m;
        const double s1 = 0.5 * (1 - std::cos(kPi * s0)), ds1 = 0.5 * kPi * std::sin(kPi * s0);
        const double s2 = 0.5 * (1 - std::cos(kPi * s1)), ds2 = 0.5 * kPi * std::sin(kPi * s1) * ds1;
        const double theta = t0 + (t1 - t0) * s2;
        const double dtheta = (t1 - t0) * ds2 / m;
        ref += 2 * disc_overlap_area(R * std::cos(theta), rho, d) * R * std::cos(theta) * dtheta;
      }
    }
    EXPECT_NEAR(sphere_in_cylinder(R, d, rho) / ref, 1.0, 1e-10) << "R " << R << " d " << d << " rho " << rho;
  }
}

TEST(PartialVolume, SumsToSphereVolumeRandomLayouts) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int layout = 0; layout < 30; ++layout) {
    Bins b;
    b.n = 1 + static_cast<int>(u(rng) * 40);
    const int kind = layout % 3;  // 0 slabs, 1 shells, 2 periodic slabs
    if (kind == 1) {
      b.axis = Axis::r;
      b.lo = 0.0;
      b.hi = 0.01 + 0.02 * u(rng);
      b.cx = 0.001 * u(rng);
      b.cy = -0.001 * u(rng);
    } else {
      b.axis = static_cast<Axis>(layout % 2 == 0 ? 1 : 2);
      b.lo = -0.01 - 0.01 * u(rng);
      b.hi = 0.01 + 0.01 * u(rng);
      if (kind == 2) {
        b.periodic = true;
        b.period_lo = b.lo;
        b.period = b.hi - b.lo;
      }
    }
    for (int s = 0; s < 50; ++s) {
      const double R = 1e-3 * (1 + 0.1 * (2 * u(rng) - 1)) * (u(rng) < 0.5 ? 1.0 : 1.5);
      Vec3 c{u(rng) * 0.01, u(rng) * 0.01, u(rng) * 0.01};
      if (kind == 1) {
        const double r = R + (b.hi - 2 * R - 0.0015) * u(rng), a = 2 * kPi * u(rng);
        c.x = b.cx + r * std::cos(a);
        c.y = b.cy + r * std::sin(a);
      } else {
        const int ax = static_cast<int>(b.axis);
        // Periodic: anywhere, also straddling the faces; else fully inside the range.
        c[ax] = kind == 2 ? b.lo + (b.hi - b.lo) * u(rng) : b.lo + R + (b.hi - b.lo - 2 * R) * u(rng);
      }
      EXPECT_NEAR(sum_parts(b, c, R) / sphere_volume(R), 1.0, 1e-12) << "layout " << layout;
    }
  }
}

TEST(PartialVolume, PeriodicStraddlingSphereContributesToBothSides) {
  Bins b;
  b.axis = Axis::x;
  b.n = 10;
  b.lo = 0.0;
  b.hi = 0.02;
  b.periodic = true;
  b.period_lo = 0.0;
  b.period = 0.02;
  const double R = 1e-3;
  std::vector<std::pair<int, double>> parts;
  b.sphere({0.0004, 0, 0}, R, parts);  // 0.6 mm of it lies beyond x = 0
  double first = 0, last = 0;
  for (const auto& [k, v] : parts) (k == 0 ? first : last) += v;
  EXPECT_NEAR(last, sphere_below(R, -0.0004), 1e-18);
  EXPECT_NEAR(first + last, sphere_volume(R), 1e-12 * sphere_volume(R));
}

TEST(PartialVolume, MonteCarloSlabsShellsPeriodic) {
  std::mt19937_64 rng(3);
  Bins slabs;
  slabs.axis = Axis::y;
  slabs.n = 7;
  slabs.lo = -0.0021;
  slabs.hi = 0.0021;
  expect_mc_agrees(slabs, {0, 0.0003, 0}, 1.1e-3, rng);
  Bins per = slabs;
  per.axis = Axis::z;
  per.periodic = true;
  per.period_lo = per.lo;
  per.period = per.hi - per.lo;
  expect_mc_agrees(per, {0, 0, 0.0017}, 1.2e-3, rng);
  Bins shells;
  shells.axis = Axis::r;
  shells.n = 6;
  shells.lo = 0.0;
  shells.hi = 0.006;
  expect_mc_agrees(shells, {0.0015, 0.0008, 0}, 1.4e-3, rng);
  expect_mc_agrees(shells, {0.0002, -0.0001, 0}, 1.0e-3, rng);  // around the axis itself
}

TEST(Segment, FractionsSlabAndShell) {
  Bins b;
  b.axis = Axis::y;
  b.n = 3;
  b.lo = 0.0;
  b.hi = 0.003;
  std::vector<std::pair<int, double>> parts;
  b.segment({0, 0.0, 0}, {0.001, 0.003, 0}, parts);  // through all three bins equally
  ASSERT_EQ(parts.size(), 3u);
  for (const auto& [k, w] : parts) EXPECT_NEAR(w, 1.0 / 3.0, 1e-12);
  Bins r;
  r.axis = Axis::r;
  r.n = 2;
  r.lo = 0.0;
  r.hi = 2.0;
  parts.clear();
  r.segment({-1.5, 0, 0}, {3.0, 0, 0}, parts);  // x from −1.5 to 1.5: |x| < 1 is 2/3 of it
  double in0 = 0, in1 = 0;
  for (const auto& [k, w] : parts) (k == 0 ? in0 : in1) += w;
  EXPECT_NEAR(in0, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(in1, 1.0 / 3.0, 1e-12);
}

TEST(PartialVolume, SectorShellsHoldTheirShareOfTheTurn) {
  // Spheres packed in a periodic sector of angle Θ = 0.3 rad (centres well inside r): the solids
  // fraction from shells with turn_fraction = Θ/2π equals the spheres' volume over the sector's.
  using namespace demix::analysis;
  const double theta = 0.3, r1 = 0.05, r2 = 0.08, h = 0.01, R = 1e-3;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Bins b;
  b.axis = Axis::r;
  b.n = 1;
  b.lo = r1;
  b.hi = r2;
  b.extent = h;
  b.turn_fraction = theta / (2.0 * std::numbers::pi);
  double inside = 0.0, expected = 0.0;
  std::vector<std::pair<int, double>> parts;
  for (int k = 0; k < 200; ++k) {
    const double r = r1 + R + (r2 - r1 - 2 * R) * u(rng), a = theta * u(rng);
    parts.clear();
    b.sphere({r * std::cos(a), r * std::sin(a), h * u(rng)}, R, parts);
    for (const auto& [bin, v] : parts) inside += v;
    expected += 4.0 / 3.0 * std::numbers::pi * R * R * R;
  }
  const double sector_volume = 0.5 * theta * (r2 * r2 - r1 * r1) * h;
  EXPECT_NEAR(b.volume(0), sector_volume, 1e-15);
  EXPECT_NEAR(inside / b.volume(0), expected / sector_volume, 1e-12);
}
