// Tangential springs across the faces of a rotational sector [§2.2, SPEC §1.2 note]: a spring
// lives in the frame of the particle whose list entry holds it, and a pair that meets through a
// face is seen in two frames rotated by the sector angle Θ. A pair listed from both sides (each
// owner meets a ghost of the other) holds ξ_ij in i's frame and ξ_ji in j's frame, with
// ξ_ji = −R ξ_ij, R the rotation from i's frame into j's. Springs handed over at rebuilds, and
// rotated with a particle that is wrapped back into the sector, must keep that, and then the
// trajectory cannot depend on how often the lists are rebuilt.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <utility>

#include "../support/systems.hpp"
#include "demix/core/error.hpp"

using namespace demix;

namespace {

constexpr double kTheta = 0.2;  // sector angle, rad
constexpr double kRin = 0.050, kRout = 0.080, kTop = 0.018;

/// A dense annular sector of frictional, damped 2 mm and 3 mm spheres between cylinders, on a
/// base rotating at 6 rad/s, under gravity, swirling at about 0.5 m/s so that many touching
/// pairs cross the faces.
Simulation sheared_sector(double skin, int sort_every, int steps = 4000) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  sys.domain.sector_angle = kTheta;
  sys.domain.sector_inner_radius = kRin;
  sys.domain.lo = {-kRout, -kRout, 0.0};
  sys.domain.hi = {kRout, kRout, kTop};
  sys.motions.push_back(Motion::rotating(6.0, {0, 0, 0}, {0, 0, 1}));
  sys.walls.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0, 0, "base", {}});
  sys.walls.cylinders.push_back({{0, 0, 0}, {0, 0, 1}, kRin, false, 0, -1, "inner"});
  sys.walls.cylinders.push_back({{0, 0, 0}, {0, 0, 1}, kRout, true, 0, -1, "outer"});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a = 2.95e-3;  // lattice spacing in r, z and arc length at r: no initial overlap
  std::int64_t id = 0;
  int site = 0;
  for (double r = kRin + 1.6e-3; r < kRout - 1.6e-3; r += a) {
    const int n_theta = static_cast<int>(kTheta * r / a);
    for (int k = 0; k < n_theta; ++k) {
      for (double z = 1.6e-3; z < kTop - 1.6e-3; z += a, ++site) {
        const int s = site % 2;
        const double rad = sys.model.species[static_cast<std::size_t>(s)].mean_radius() * (1.0 + 0.1 * u(rng));
        const double th = (k + 0.5) * kTheta / n_theta;
        const Vec3 x{r * std::cos(th), r * std::sin(th), z};
        const Vec3 swirl = 8.0 * Vec3{-x.y, x.x, 0.0};
        sys.particles.add(id++, s, rad, sphere_mass(2520.0, rad), x, swirl + 0.3 * Vec3{u(rng), u(rng), u(rng)},
                          50.0 * Vec3{u(rng), u(rng), u(rng)});
      }
    }
  }
  sys.gravity = {0, 0, -300.0};  // packs the layers onto the base within the run: lasting contacts
  opt.dt = 2e-6;
  opt.threads = 1;
  opt.skin = skin;
  opt.sort_every = sort_every;
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  sim.run(steps);
  return sim;
}

double azimuth(const Vec3& x) { return std::atan2(x.y, x.x); }

/// Difference of two positions of one particle that may be wrapped in one run and not in the
/// other: the second is first rotated by the multiple of Θ that brings it nearest the first.
double wrapped_distance(const Vec3& a, const Vec3& b) {
  const double turns = std::round((azimuth(a) - azimuth(b)) / kTheta);
  return norm(a - rotate_z(b, std::cos(turns * kTheta), std::sin(turns * kTheta)));
}

}  // namespace

/// Over the pairs that touch through a face and are listed from both sides, the largest
/// |ξ_ji + R ξ_ij| / |ξ_ij|; `loaded` counts the pairs compared.
double worst_face_mismatch(const Simulation& sim, std::size_t& loaded) {
  const Particles& P = sim.particles();
  std::map<std::pair<std::int64_t, std::int64_t>, ContactRecord> across;  // (id_i, id_j), j a ghost
  for (const ContactRecord& c : sim.contacts()) {
    if (c.id_j >= 0 && c.j >= P.n_owned) across.emplace(std::make_pair(c.id_i, c.id_j), c);
  }
  double worst = 0.0;
  for (const auto& [key, ij] : across) {
    const auto it = across.find({key.second, key.first});
    if (it == across.end()) {
      ADD_FAILURE() << "the pair " << key.first << "-" << key.second << " is listed from one side only";
      continue;
    }
    const ContactRecord& ji = it->second;
    // R: from i's frame (where the ghost of j sits) into j's frame (where the ghost of i sits).
    const double angle = azimuth(P.pos[ji.i]) - azimuth(P.pos[ij.j]);
    const Vec3 expected = -1.0 * rotate_z(ij.spring, std::cos(angle), std::sin(angle));
    if (norm(ij.spring) < 1e-9) continue;
    ++loaded;
    worst = std::max(worst, norm(ji.spring - expected) / norm(ij.spring));
  }
  return worst;
}

TEST(SectorHistory, PairsListedFromBothSidesHoldRotatedOppositeSprings) {
  // Checked every 20 steps of the last part of a run that rebuilds its lists (and wraps particles
  // across the faces) every few steps: a hand-over that loses the rotation shows until the pair
  // separates.
  Simulation sim = sheared_sector(0.3e-3, 1, 1000);
  std::size_t loaded = 0;
  double worst = 0.0;
  for (int k = 0; k < 150; ++k) {
    sim.run(20);
    worst = std::max(worst, worst_face_mismatch(sim, loaded));
  }
  EXPECT_GT(loaded, 500u);  // the test sees springs across the faces
  EXPECT_LT(worst, 1e-9);
}

TEST(SectorHistory, TrajectoriesDoNotDependOnHowOftenListsAreRebuilt) {
  // Few rebuilds (wide skin, no reordering) against a rebuild — with wraps across the faces and
  // reordering — nearly every step.
  const Simulation few = sheared_sector(1.5e-3, 0, 2000), many = sheared_sector(2e-6, 1, 2000);
  EXPECT_LT(few.rebuild_count(), 100);
  EXPECT_GT(many.rebuild_count(), 1900);
  double worst = 0.0;
  for (std::size_t k = 0; k < few.particles().n_owned; ++k) {
    const long i = many.local_index(few.particles().id[k]);
    ASSERT_GE(i, 0);
    worst =
        std::max(worst, wrapped_distance(few.particles().pos[k], many.particles().pos[static_cast<std::size_t>(i)]));
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(SectorHistory, RefusedWhereAPartnerCouldHaveTwoImages) {
  // Two images of one point at radius R are a chord 2 R sin(Θ/2) apart, a little less than the
  // arc R Θ: a sector whose arc holds two interaction ranges at R_i but whose chord does not is
  // refused, and so is one that only the run's wider skin makes too narrow.
  Domain d;
  d.sector_angle = 0.5;
  const double cutoff = 3.6e-3;
  d.sector_inner_radius = 2.0 * cutoff / (2.0 * std::sin(0.25)) * (1.0 - 1e-3);  // chord just short
  ASSERT_GT(d.sector_angle * d.sector_inner_radius, 2.0 * cutoff);               // the arc is long enough
  try {
    d.validate(cutoff);
    ADD_FAILURE() << "a sector too narrow at R_i was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("chord"), std::string::npos) << e.what();
  }
  d.sector_inner_radius *= 1.01;
  EXPECT_NO_THROW(d.validate(cutoff));
  d.sector_inner_radius = 0.0;  // a sector must say how close to the axis particles come
  EXPECT_THROW(d.validate(cutoff), InputError);
  // The engine checks with its own skin: 1.5 mm passes at R_i = 50 mm and Θ = 0.2, 2.5 mm does not.
  EXPECT_NO_THROW(sheared_sector(1.5e-3, 0, 1));
  EXPECT_THROW(sheared_sector(2.5e-3, 0, 1), InputError);
}
