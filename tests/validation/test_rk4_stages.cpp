// RK4 [SPEC §1.5] evaluates forces at three positions inside each step: the neighbour lists must
// hold for those too, not only for the step's end. A stage whose positions leave the lists'
// validity starts the step again from lists built at its start, so that the trajectory does not
// depend on how often the lists are rebuilt. The springs it reports obey the Coulomb limit
// [3.8]: k_t δ^{1/2} |δ_t| ≤ μ |F_n|.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/systems.hpp"

using namespace demix;

namespace {

/// A frictional box (6³ spheres 3.1 mm apart, no initial overlap), periodic in x and y, pressed by a strong
/// gravity (300 m/s²) onto a floor that moves at 0.3 m/s along x (it drags the bottom layer:
/// contacts slide), integrated with RK4.
Simulation sheared_box(double skin, int steps) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 6, 18.6e-3, 0.3, 60.0, 31);
  sys.domain.periodic = {true, true, false};
  sys.motions.push_back(Motion::translating({0.3, 0, 0}));
  sys.walls.planes.push_back({{0, 0, -0.3e-3}, {0, 0, 1}, 0, 0, "floor"});
  sys.gravity = {0, 0, -300.0};
  opt.dt = 2e-6;
  opt.integrator = Integrator::rk4;
  opt.threads = 1;
  opt.skin = skin;
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  sim.run(steps);
  return sim;
}

}  // namespace

TEST(Rk4Stages, TrajectoriesDoNotDependOnHowOftenListsAreRebuilt) {
  const Simulation wide = sheared_box(1.5e-3, 2500), thin = sheared_box(10e-6, 2500);
  EXPECT_LT(wide.rebuild_count(), 60);
  EXPECT_GT(thin.rebuild_count(), 300);
  EXPECT_GT(thin.stage_rebuild_count(), 10);  // stages that left the thin lists were caught
  double worst = 0.0;
  const double L = 18.6e-3;
  for (std::size_t k = 0; k < wide.particles().n_owned; ++k) {
    const long i = thin.local_index(wide.particles().id[k]);
    ASSERT_GE(i, 0);
    Vec3 d = wide.particles().pos[k] - thin.particles().pos[static_cast<std::size_t>(i)];
    for (int a = 0; a < 2; ++a) d[a] -= L * std::round(d[a] / L);  // wrapped in one run only
    worst = std::max(worst, norm(d));
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(Rk4Stages, ReportedSpringsObeyTheCoulombLimit) {
  // After the law's Coulomb reset a spring ξ either slides, k_t δ^½ |ξ| = μ |F_n|, or sticks,
  // |k_t δ^½ ξ + η_t δ^¼ v_t| ≤ μ |F_n| (v_t the tangential relative velocity of the record's
  // state): the smaller of the two never exceeds μ |F_n|. A spring that RK4's combination of
  // stage rates carried past the limit breaks both.
  const Simulation sim = sheared_box(0.3e-3, 2500);
  const Particles& P = sim.particles();
  std::size_t sliding = 0;
  double worst = -1.0;
  for (const ContactRecord& c : sim.contacts()) {
    if (c.id_j < 0) continue;  // pairs: their parameters are the table's
    const PairParams pp = sim.model().table_params(P.species[c.i], P.species[c.j], false);
    const Vec3& n = c.normal;
    const Vec3 vrel =
        (P.vel[c.j] + cross(P.omega[c.j], -P.radius[c.j] * n)) - (P.vel[c.i] + cross(P.omega[c.i], P.radius[c.i] * n));
    const Vec3 vt = vrel - dot(vrel, n) * n;
    const Vec3 elastic = (pp.kt * std::sqrt(c.overlap)) * c.spring;
    const Vec3 damping = (pp.eta_t * std::pow(c.overlap, 0.25)) * vt;
    const double cap = pp.mu * std::fabs(dot(c.force, n));
    if (norm(elastic) > (1.0 - 1e-9) * cap) ++sliding;
    worst = std::max(worst, std::min(norm(elastic), norm(elastic + damping)) / cap - 1.0);
  }
  EXPECT_GT(sliding, 5u);  // the floor makes contacts slide
  EXPECT_LT(worst, 1e-9);
}
