// Single spheres on planes: static Hertz overlap (test 4), rolling and sliding on an incline
// (test 6), and a sphere on a rotating plate (test 9, second part).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "demix/contact/presets.hpp"
#include "demix/engine/simulation.hpp"

using namespace demix;

namespace {

constexpr double g = 9.81;

/// A 2 mm glass-soft sphere at rest on the plane z = 0 (normal +z) under gravity `grav`,
/// placed at its static overlap for the normal gravity component.
Simulation sphere_on_plane(const Vec3& grav, int motion = -1, std::vector<Motion> motions = {}) {
  System sys;
  EngineOptions opt;
  sys.motions = std::move(motions);
  Preset p = make_preset("glass-soft");
  sys.model = p.model;
  const double r = 1e-3;
  const double m = sphere_mass(2520.0, r);
  const PairParams w = sys.model.table_wall_params(0, 0);
  const double d0 = std::pow(m * std::fabs(grav.z) / w.kn, 2.0 / 3.0);
  sys.particles.add(0, 0, r, m, {0.02, 0, r - d0});
  sys.walls.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0, motion, "base"});
  sys.gravity = grav;
  opt.dt = 2e-6;
  opt.threads = 1;
  opt.skin = 2e-4;
  Simulation sim(std::move(sys), opt);
  return sim;
}

}  // namespace

TEST(SingleSphere, RestsAtHertzOverlap) {
  // Test 4: k_n δ^{3/2} = m g  →  δ = (m g / k_n)^{2/3}, within 0.1 %.
  Simulation sim = sphere_on_plane({0, 0, -g});
  sim.edit_particles([](Particles& p) { p.pos[0].z += 2e-7; });  // start off equilibrium: it must settle by itself
  sim.setup();
  sim.run(100000);  // 0.2 s: the contact oscillation (period ≈ 0.6 ms) has decayed
  const double m = sim.particles().mass[0];
  const double kn = sim.model().table_wall_params(0, 0).kn;
  const double expected = std::pow(m * g / kn, 2.0 / 3.0);
  const double overlap = 1e-3 - sim.particles().pos[0].z;
  std::printf("resting overlap %.6e m, Hertz %.6e m, relative error %.2e\n", overlap, expected, overlap / expected - 1);
  EXPECT_NEAR(overlap / expected, 1.0, 1e-3);
  EXPECT_LT(norm(sim.particles().vel[0]), 1e-6);
}

namespace {

/// Acceleration along x of a sphere on an incline of angle theta (gravity tilted instead).
double incline_acceleration(double theta_deg) {
  const double th = theta_deg * M_PI / 180;
  Simulation sim = sphere_on_plane({g * std::sin(th), 0, -g * std::cos(th)});
  sim.setup();
  sim.run(20000);  // 0.04 s of transient (spring loading, normal oscillation)
  const double t1 = sim.time(), v1 = sim.particles().vel[0].x;
  sim.run(50000);  // measure over the next 0.1 s
  return (sim.particles().vel[0].x - v1) / (sim.time() - t1);
}

}  // namespace

TEST(SingleSphere, RollsBelowSlipAngleAndSlidesAbove) {
  // Test 6: rolling without slip needs tan θ < 7/2 μ (θ < 54.5° for μ = 0.4); then a = 5/7 g sin θ.
  // Above, the sphere slides with a = g (sin θ − μ cos θ).
  const double mu = 0.4;
  for (double theta : {10.0, 20.0, 35.0}) {
    const double a = incline_acceleration(theta);
    const double expected = 5.0 / 7.0 * g * std::sin(theta * M_PI / 180);
    std::printf("incline %4.1f deg rolling: a = %.6f, 5/7 g sin = %.6f (%.2e)\n", theta, a, expected, a / expected - 1);
    EXPECT_NEAR(a / expected, 1.0, 0.01) << theta;
  }
  for (double theta : {60.0, 70.0}) {
    const double th = theta * M_PI / 180;
    const double a = incline_acceleration(theta);
    const double expected = g * (std::sin(th) - mu * std::cos(th));
    std::printf("incline %4.1f deg sliding: a = %.6f, g(sin - mu cos) = %.6f (%.2e)\n", theta, a, expected,
                a / expected - 1);
    EXPECT_NEAR(a / expected, 1.0, 0.01) << theta;
  }
}

TEST(SingleSphere, OnRotatingPlateRollsWithoutSlip) {
  // Test 9 (second part): a sphere set on a plate rotating at Ω slips until its contact point
  // moves with the plate's surface; then it rolls without slip, and (classic result for a
  // uniform sphere on a turntable) its centre circles at the rate 2Ω/7.
  const double omega = 2.0;  // rad/s
  Simulation sim = sphere_on_plane({0, 0, -g}, 0, {Motion::rotating(omega)});
  sim.setup();
  sim.run(100000);  // 0.2 s: the slip has stopped
  auto slip = [&]() {
    const Particles& p = sim.particles();
    const Vec3 contact = p.pos[0] - Vec3{0, 0, p.radius[0]};
    const Vec3 plate = sim.motions()[0].velocity_at(contact, sim.time());
    const Vec3 point = p.vel[0] + cross(p.omega[0], Vec3{0, 0, -p.radius[0]});
    return norm(point - plate) / norm(plate);
  };
  EXPECT_LT(slip(), 1e-3);
  const Vec3 v1 = sim.particles().vel[0];
  const double t1 = sim.time();
  sim.run(100000);
  const Vec3 v2 = sim.particles().vel[0];
  const double turned = std::atan2(cross(v1, v2).z, dot(v1, v2));
  const double rate = turned / (sim.time() - t1);
  std::printf("rotating plate: slip %.2e, velocity turns at %.6f rad/s, 2/7 Omega = %.6f\n", slip(), rate,
              2.0 / 7.0 * omega);
  EXPECT_LT(slip(), 1e-3);
  EXPECT_NEAR(rate / (2.0 / 7.0 * omega), 1.0, 0.01);
}
