// Exact partial volumes of spheres in 2-D cells (r–z, y–z grids) and in slabs or shells restricted
// to a z slab (SPEC §3.1, [3.16]): sums against the sphere volume, an independent slicing
// direction (the transposed grid), the 1-D shells, and Monte Carlo.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "demix/analysis/bins.hpp"

using demix::Vec3;
using namespace demix::analysis;

namespace {

constexpr double kPi = std::numbers::pi;

double ball(double R) { return 4.0 / 3.0 * kPi * R * R * R; }

std::map<int, double> cells(const Bins& b, const Vec3& c, double R) {
  std::vector<std::pair<int, double>> v;
  b.sphere(c, R, v);
  std::map<int, double> m;
  for (const auto& [k, x] : v) m[k] += x;
  return m;
}

Bins yz_grid() {
  Bins b;
  b.axis = Axis::y;
  b.n = 5;
  b.lo = -0.01;
  b.hi = 0.01;
  b.n2 = 4;
  b.axis2 = Axis::z;
  b.lo2 = 0.0;
  b.hi2 = 0.012;
  b.extent = 0.03;  // box length along x
  return b;
}

Bins rz_grid() {
  Bins b;
  b.axis = Axis::r;
  b.n = 6;
  b.lo = 0.0;
  b.hi = 0.012;
  b.cx = 0.001;
  b.cy = -0.002;
  b.n2 = 5;
  b.axis2 = Axis::z;
  b.lo2 = 0.0;
  b.hi2 = 0.01;
  return b;
}

/// Monte Carlo: the fraction of N uniform points in the sphere's bounding cube that lie in the
/// sphere and in each cell (located with Bins::locate, independent of the quadrature).
std::map<int, std::pair<double, double>> monte_carlo(const Bins& b, const Vec3& c, double R, int N,
                                                     std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-R, R);
  std::map<int, int> hits;
  for (int i = 0; i < N; ++i) {
    const Vec3 d{U(rng), U(rng), U(rng)};
    if (d.x * d.x + d.y * d.y + d.z * d.z >= R * R) continue;
    ++hits[b.locate(c + d)];
  }
  const double cube = 8 * R * R * R;
  std::map<int, std::pair<double, double>> out;  // cell → (volume, 1σ)
  for (const auto& [k, h] : hits) {
    const double p = static_cast<double>(h) / N;
    out[k] = {p * cube, std::sqrt(p * (1 - p) / N) * cube};
  }
  return out;
}

}  // namespace

TEST(Cells, SliceFunctionsClosedForms) {
  const double R = 1.3e-3;
  // Whole slices: the slab of the sphere between z0 and z1 in closed form.
  EXPECT_NEAR(sphere_below_in_slab(R, 2 * R, -0.4 * R, 0.7 * R), sphere_below(R, 0.7 * R) - sphere_below(R, -0.4 * R),
              1e-15 * ball(R));
  EXPECT_EQ(sphere_below_in_slab(R, -R, -R, R), 0.0);
  // All heights: the sphere–plane cap; half by symmetry.
  for (double e : {-0.9, -0.31, 0.0, 0.2, 0.77}) {
    EXPECT_NEAR(sphere_below_in_slab(R, e * R, -R, R), sphere_below(R, e * R), 1e-13 * ball(R)) << e;
    EXPECT_NEAR(sphere_below_in_slab(R, e * R, 0.0, R), 0.5 * sphere_below(R, e * R), 1e-13 * ball(R)) << e;
  }
  // Cylinder over all heights = the 1-D sphere–cylinder volume (quadrature over |z| there).
  for (double d : {0.0, 0.4e-3, 1.2e-3, 3e-3})
    for (double rho : {0.3e-3, 1.1e-3, 2.0e-3, 3.5e-3})
      EXPECT_NEAR(sphere_in_cylinder_slab(R, d, rho, -R, R), sphere_in_cylinder(R, d, rho), 1e-13 * ball(R))
          << d << " " << rho;
}

TEST(Cells, GridVolumesSumToTheSphere) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> Y(-0.008, 0.008), Z(0.002, 0.010), X(0.0, 0.03), Rd(0.8e-3, 1.6e-3);
  for (const Bins& b : {yz_grid(), rz_grid()}) {
    double worst = 0.0;
    for (int i = 0; i < 300; ++i) {
      const double R = Rd(rng);
      // Wholly inside the grid (r–z: z in [0, 0.01], r < 0.012 about (0.001, −0.002)).
      const Vec3 c = b.axis == Axis::r ? Vec3{0.001 + 0.7 * Y(rng), -0.002 + 0.7 * Y(rng), 0.8 * Z(rng)}
                                       : Vec3{X(rng), Y(rng), Z(rng)};
      double sum = 0.0;
      for (const auto& [k, v] : cells(b, c, R)) {
        EXPECT_GE(k, 0);
        EXPECT_LT(k, b.count());
        EXPECT_GT(v, 0.0);
        sum += v;
      }
      worst = std::max(worst, std::fabs(sum / ball(R) - 1.0));
    }
    EXPECT_LT(worst, 1e-12) << (b.axis == Axis::r ? "r-z" : "y-z");
    std::printf("%s grid: sum of cell volumes / sphere volume - 1: worst %.2e over 300 spheres\n",
                b.axis == Axis::r ? "r-z" : "y-z", worst);
  }
  // Cell volumes: the grid's total.
  for (const Bins& b : {yz_grid(), rz_grid()}) {
    double v = 0.0;
    for (int k = 0; k < b.count(); ++k) v += b.volume(k);
    const double expect = b.axis == Axis::r ? kPi * 0.012 * 0.012 * 0.01 : 0.02 * 0.012 * 0.03;
    EXPECT_NEAR(v, expect, 1e-14 * expect);
  }
}

TEST(Cells, TransposedGridSlicesTheOtherWay) {
  // Cell (y_i, z_j) of the y–z grid (slices normal to z) and cell (z_j, y_i) of the z–y grid
  // (slices normal to y) are the same volume computed two independent ways.
  const Bins a = yz_grid();
  Bins t;
  t.axis = Axis::z;
  t.n = a.n2;
  t.lo = a.lo2;
  t.hi = a.hi2;
  t.n2 = a.n;
  t.axis2 = Axis::y;
  t.lo2 = a.lo;
  t.hi2 = a.hi;
  t.extent = a.extent;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> Y(-0.011, 0.011), Z(-0.001, 0.013), Rd(0.8e-3, 2.6e-3);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double R = Rd(rng);
    const Vec3 c{0.01, Y(rng), Z(rng)};
    auto ma = cells(a, c, R), mt = cells(t, c, R);
    for (int i1 = 0; i1 < a.n; ++i1)
      for (int j2 = 0; j2 < a.n2; ++j2)
        worst = std::max(worst, std::fabs(mt[j2 * t.n2 + i1] - ma[i1 * a.n2 + j2]) / ball(R));
  }
  EXPECT_LT(worst, 1e-12);
  std::printf("y-z vs z-y grid: worst cell difference / sphere volume %.2e\n", worst);
}

TEST(Cells, RzRowsSumToTheShells) {
  // Summed over the z rows, an r–z grid that covers the sphere's heights gives the 1-D shells.
  Bins g = rz_grid();
  g.lo2 = -0.01;
  g.hi2 = 0.02;
  g.n2 = 7;
  Bins s = g;
  s.n2 = 0;
  s.extent = 0.03;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-0.008, 0.008), Rd(0.8e-3, 1.6e-3);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double R = Rd(rng);
    const Vec3 c{U(rng), U(rng), 0.0012 * i / 20.0};
    std::map<int, double> rows;
    for (const auto& [k, v] : cells(g, c, R)) rows[k / g.n2] += v;
    for (const auto& [k, v] : cells(s, c, R)) worst = std::max(worst, std::fabs(rows[k] - v) / ball(R));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(Cells, MonteCarloAgreement) {
  // Spheres cut by several cells of each grid, and the z-restricted shells.
  Bins zr = rz_grid();
  zr.n2 = 1;
  zr.lo2 = 0.0041;
  zr.hi2 = 0.0057;
  zr.restrict_only = true;
  const Bins grids[3] = {yz_grid(), rz_grid(), zr};
  const Vec3 centres[3] = {{0.01, 0.0057, 0.0029}, {0.0043, -0.0009, 0.0021}, {0.0049, 0.0017, 0.0046}};
  int cut = 0;
  for (int g = 0; g < 3; ++g) {
    const double R = 1.5e-3;
    const auto exact = cells(grids[g], centres[g], R);
    const auto mc = monte_carlo(grids[g], centres[g], R, 2'000'000, 17 + static_cast<std::uint64_t>(g));
    for (const auto& [k, ve] : exact) {
      const auto it = mc.find(k);
      ASSERT_NE(it, mc.end()) << k;
      EXPECT_NEAR(ve, it->second.first, 5 * it->second.second + 1e-15) << "grid " << g << " cell " << k;
      ++cut;
    }
    for (const auto& [k, vm] : mc) {
      if (k >= 0) {
        EXPECT_TRUE(exact.count(k)) << "grid " << g << " cell " << k << " " << vm.first;
      }
    }
  }
  EXPECT_GE(cut, 12);  // the spheres are cut by many cells
}

TEST(Cells, ZRestrictedShellsSumToTheSlabOfTheSphere) {
  // Shells restricted to lo2 < z < hi2: over the shells, the sphere's part in the slab, exactly.
  Bins b = rz_grid();
  b.n2 = 1;
  b.restrict_only = true;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> U(-0.007, 0.007), Z(-0.001, 0.011), Rd(0.8e-3, 1.6e-3);
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    const double R = Rd(rng);
    const Vec3 c{U(rng), U(rng), Z(rng)};
    double sum = 0.0;
    for (const auto& [k, v] : cells(b, c, R)) sum += v;
    const double slab = sphere_below(R, b.hi2 - c.z) - sphere_below(R, b.lo2 - c.z);
    worst = std::max(worst, std::fabs(sum - slab) / ball(R));
  }
  EXPECT_LT(worst, 1e-12);
  std::printf("z-restricted shells: worst |sum - slab| / sphere volume %.2e\n", worst);
  // The shell volume is that of the annulus times the slab height.
  EXPECT_NEAR(b.volume(2), kPi * (0.006 * 0.006 - 0.004 * 0.004) * 0.01, 1e-18);
}

TEST(Cells, PeriodicGridImages) {
  // Periodic in both axes: a sphere across both faces is counted whole.
  Bins b = yz_grid();
  b.periodic = true;
  b.period = 0.02;
  b.periodic2 = true;
  b.period2 = 0.012;
  const double R = 1.4e-3;
  double sum = 0.0;
  std::map<int, double> m = cells(b, {0.01, 0.0095, 0.0115}, R);
  for (const auto& [k, v] : m) sum += v;
  EXPECT_NEAR(sum, ball(R), 1e-12 * ball(R));
  EXPECT_TRUE(m.count(0 * b.n2 + 0));          // wrapped to y = lo, z = lo
  EXPECT_TRUE(m.count((b.n - 1) * b.n2 + 3));  // and at y = hi, z = hi
}

TEST(Cells, SegmentFractionsInCells) {
  // A branch segment through several cells: the fractions sum to 1 and match dense sampling.
  for (const Bins& b : {yz_grid(), rz_grid()}) {
    const Vec3 a{0.002, -0.0071, 0.0013}, d{0.005, 0.0123, 0.0079};
    std::vector<std::pair<int, double>> out;
    b.segment(a, d, out);
    std::map<int, double> m;
    double sum = 0.0;
    for (const auto& [k, f] : out) {
      m[k] += f;
      sum += f;
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    EXPECT_GE(m.size(), 3u);
    const int N = 200000;
    std::map<int, double> s;
    for (int i = 0; i < N; ++i) s[b.locate(a + d * ((i + 0.5) / N))] += 1.0 / N;
    for (const auto& [k, f] : m) EXPECT_NEAR(f, s[k], 2.0 / N) << k;
  }
}
