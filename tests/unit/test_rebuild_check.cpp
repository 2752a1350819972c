// When the Verlet lists expire (engine/rebuild_check.hpp): the relative-displacement bound keeps
// a list for the whole skin under shared motion, still rebuilds before a contact can be missed,
// and still rebuilds before a particle reaches an unlisted static wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "../support/systems.hpp"
#include "demix/engine/rebuild_check.hpp"
#include "demix/engine/simulation.hpp"

using namespace demix;

namespace {

constexpr double kSkin = 3e-4;

/// The verdict for a set of displacements, with the second pass done over the same set; `passes`
/// counts the second passes.
bool expired(const std::vector<Vec3>& d, bool translated, int* passes = nullptr) {
  DisplacementBounds b;
  for (const Vec3& v : d) b.add(v);
  return lists_expired(b, kSkin, translated, [&] {
    if (passes) ++*passes;
    double far2 = 0.0;
    for (const Vec3& v : d) far2 = std::max(far2, norm2(v - b.centre()));
    return far2;
  });
}

/// Fixed spheres (Δx = 0) and free ones all moved by the same z plus a small spread in x.
std::vector<Vec3> plug_past_fixed(double z) {
  std::vector<Vec3> d(10, Vec3{});
  for (int k = 0; k < 40; ++k) d.push_back({1e-6 * (k % 5 - 2), 0.0, z});
  return d;
}

/// Six particles at ±h s along each axis around a shared displacement of 0.3 s along z.
std::vector<Vec3> shifted_star(double h) {
  const Vec3 u{0, 0, 0.3 * kSkin};
  const double a = h * kSkin;
  return {u + Vec3{a, 0, 0},  u + Vec3{-a, 0, 0}, u + Vec3{0, a, 0},
          u + Vec3{0, -a, 0}, u + Vec3{0, 0, a},  u + Vec3{0, 0, -a}};
}

}  // namespace

TEST(RebuildCheck, ShearedMotionPastFixedSpheresKeepsTheListForTheWholeSkin) {
  // The common criterion (max |Δx| > s / 2) would rebuild at z = 0.51 s; only relative motion
  // counts, so the list holds until the free spheres have moved by the skin, and the wall bound
  // (max |Δx| ≤ s) ends it just past that.
  EXPECT_FALSE(expired(plug_past_fixed(-0.51 * kSkin), true));
  EXPECT_FALSE(expired(plug_past_fixed(-0.99 * kSkin), true));
  EXPECT_TRUE(expired(plug_past_fixed(-1.01 * kSkin), true));
}

TEST(RebuildCheck, OpposedMotionExpiresWhenTheRelativeDisplacementReachesTheSkin) {
  for (double a : {0.6, 0.98}) {
    EXPECT_FALSE(expired({{0.5 * a * kSkin, 0, 0}, {-0.5 * a * kSkin, 0, 0}}, true)) << a;
  }
  EXPECT_TRUE(expired({{0.51 * kSkin, 0, 0}, {-0.51 * kSkin, 0, 0}}, true));
  // Diagonal opposites: the box's diagonal is their distance, the centre bound the same.
  const double c = 0.51 * kSkin / std::sqrt(3.0);
  EXPECT_TRUE(expired({{c, c, c}, {-c, -c, -c}}, true));
  // Extremes of x, y and z on different particles around a shared drift: the common criterion
  // (2 max |Δx| = 1.45 s) and the box's diagonal (0.85 s · √3 = 1.47 s) would rebuild, the
  // distance from the box's centre (0.425 s for every particle) does not.
  EXPECT_FALSE(expired(shifted_star(0.425), true));
  EXPECT_TRUE(expired(shifted_star(0.51), true));
}

TEST(RebuildCheck, SectorImagesKeepTheHalfSkinCriterion) {
  // A rotated image moves by the rotated displacement: shared motion is not shared by it.
  EXPECT_FALSE(expired(plug_past_fixed(-0.49 * kSkin), false));
  EXPECT_TRUE(expired(plug_past_fixed(-0.51 * kSkin), false));
}

TEST(RebuildCheck, SecondPassOnlyWhereTheBoundsDoNotDecide) {
  int passes = 0;
  EXPECT_FALSE(expired(plug_past_fixed(-0.4 * kSkin), true, &passes));  // 2 max |Δx| ≤ s
  EXPECT_TRUE(expired(plug_past_fixed(-1.2 * kSkin), true, &passes));   // max |Δx| > s
  EXPECT_FALSE(expired({}, true, &passes));                             // no particle
  EXPECT_EQ(passes, 0);
  EXPECT_FALSE(expired(plug_past_fixed(-0.8 * kSkin), true, &passes));
  EXPECT_EQ(passes, 0) << "the box's diagonal (0.8 s) decides";
  EXPECT_FALSE(expired(shifted_star(0.425), true, &passes));
  EXPECT_EQ(passes, 1);
}

namespace {

/// A gas of free spheres streaming at `drift` among fixed ones, in a periodic box: every fourth
/// lattice site fixed, or (fixed_layer) the layer of sites nearest y = 0.
Simulation streaming_gas(const Vec3& drift, double fluctuation, bool fixed_layer = false) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 6, 20e-3, fluctuation, 30.0, 11);
  sys.motions.push_back(Motion::at_rest());
  Particles& P = sys.particles;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (fixed_layer ? (i / 6) % 6 == 0 : i % 4 == 0) {  // fill_lattice's site order: x, y, z (fastest)
      P.motion[i] = 0;
      P.inv_mass[i] = 0.0;
      P.inv_inertia[i] = 0.0;
      P.vel[i] = {};
      P.omega[i] = {};
    } else {
      P.vel[i] += drift;
    }
  }
  opt.dt = 2e-6;
  opt.skin = kSkin;
  opt.threads = 1;
  Simulation sim(std::move(sys), opt);
  return sim;
}

/// Unordered id pairs that overlap through the minimum image of the periodic box of edge L.
std::set<std::pair<std::int64_t, std::int64_t>> overlapping_pairs(const Simulation& sim, double L) {
  const Particles& P = sim.particles();
  std::set<std::pair<std::int64_t, std::int64_t>> s;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    for (std::size_t j = i + 1; j < P.n_owned; ++j) {
      if (!P.is_free(i) && !P.is_free(j)) continue;
      Vec3 d = P.pos[j] - P.pos[i];
      for (int a = 0; a < 3; ++a) d[a] -= L * std::round(d[a] / L);
      const double rs = P.radius[i] + P.radius[j];
      if (norm2(d) < rs * rs) s.insert({std::min(P.id[i], P.id[j]), std::max(P.id[i], P.id[j])});
    }
  }
  return s;
}

}  // namespace

TEST(RebuildCheck, StreamingGasMissesNoContactBetweenBuilds) {
  // Free spheres at 1.5 m/s through fixed ones, with fluctuations of 0.5 m/s: every step, the
  // contacts the engine evaluates are exactly the overlapping pairs of a brute-force search.
  Simulation sim = streaming_gas({0.3, -0.4, 1.4}, 0.5);
  sim.setup();
  std::size_t checked = 0;
  for (int s = 0; s < 600; ++s) {
    sim.step();
    std::set<std::pair<std::int64_t, std::int64_t>> found;
    for (const ContactRecord& c : sim.contacts()) {
      if (c.id_j >= 0) found.insert({std::min(c.id_i, c.id_j), std::max(c.id_i, c.id_j)});
    }
    const auto expected = overlapping_pairs(sim, 20e-3);
    ASSERT_EQ(found, expected) << "step " << s;
    checked += expected.size();
  }
  EXPECT_GT(checked, 500u) << "the gas must collide";
  EXPECT_GT(sim.rebuild_count(), 5);
}

TEST(RebuildCheck, StreamingPastFixedSpheresRebuildsOncePerSkinOfTravel) {
  // Without fluctuations, the free spheres slide along a fixed layer in their own lattice columns
  // (never touching): the list expires when they have moved by the skin relative to the fixed
  // ones, every s / (|V| dt) = 30 steps here (the half-skin criterion: every 15).
  Simulation sim = streaming_gas({0.0, 0.0, 5.0}, 0.0, true);
  sim.edit_particles([](Particles& p) {
    for (std::size_t i = 0; i < p.size(); ++i) p.radius[i] *= 0.5;  // no contacts
  });
  sim.setup();
  const std::int64_t start = sim.rebuild_count();
  sim.run(600);
  EXPECT_NEAR(static_cast<double>(sim.rebuild_count() - start), 600.0 / 30.0, 1.0);
}

TEST(RebuildCheck, APackingMovingAsAWholeStillMeetsAnUnlistedWall) {
  // All spheres move alike (no relative displacement), towards a static wall they are beyond the
  // skin from at the build: only the wall bound (max |Δx| ≤ s) rebuilds the lists in time, and
  // then every sphere bounces off the wall.
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.0);
  for (int k = 0; k < 9; ++k) {
    const double r = 1e-3, m = sphere_mass(2520.0, r);
    sys.particles.add(k, 0, r, m, {4e-3 * (k % 3), 4e-3 + 3.0 * kSkin, 4e-3 * (k / 3)}, {0.0, -0.5, 0.0});
  }
  PlaneWall floor;
  floor.point = {0, 3e-3, 0};
  floor.normal = {0, 1, 0};
  sys.walls.planes.push_back(floor);
  opt.dt = 2e-6;
  opt.skin = kSkin;
  opt.threads = 1;
  Simulation sim(std::move(sys), opt);
  sim.setup();
  sim.run(3000);  // 6 ms: 3 mm of travel, the bounce after about 1 mm
  for (std::size_t i = 0; i < sim.particles().n_owned; ++i) {
    EXPECT_GT(sim.particles().vel[i].y, 0.3) << "sphere " << i << " went through the wall";
    EXPECT_GT(sim.particles().pos[i].y, 3e-3);
  }
}
