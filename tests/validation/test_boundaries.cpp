// Walls and sector periodicity: restitution against plane and cylinder walls (test 9), and a
// particle or a pair crossing a sector face (test 8).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/systems.hpp"
#include "demix/contact/presets.hpp"
#include "demix/engine/simulation.hpp"

using namespace demix;

namespace {

/// Radial rebound of a 2 mm sphere against a cylinder of radius Rc (inside or outside).
double cylinder_restitution(bool inside) {
  System sys;
  EngineOptions opt;
  sys.model = make_preset("glass-soft").model;
  const double Rc = 0.05, r = 1e-3, v = 0.2, gap = 2e-5;
  const double m = sphere_mass(2520.0, r);
  const double x0 = inside ? Rc - r - gap : Rc + r + gap;
  sys.particles.add(0, 0, r, m, {x0, 0, 0}, {inside ? v : -v, 0, 0});
  sys.walls.cylinders.push_back({{0, 0, 0}, {0, 0, 1}, Rc, inside, 0, -1, "cylinder"});
  opt.dt = 5e-7;
  opt.threads = 1;
  Simulation sim(std::move(sys), opt);
  sim.setup();
  sim.run(2000);  // 1 ms: contact takes ≈ 0.1 ms
  return -sim.particles().vel[0].x / (inside ? v : -v);
}

}  // namespace

TEST(Walls, PlaneAndCylinderRestitution) {
  // A wall has m_eff = m and R_eff = R with the wall's material: e = 0.9 within 0.5 %.
  EXPECT_NEAR(cylinder_restitution(true), 0.9, 0.0045);
  EXPECT_NEAR(cylinder_restitution(false), 0.9, 0.0045);
  System sys;
  EngineOptions opt;
  sys.model = make_preset("glass-soft").model;
  const double r = 1.5e-3, v = 0.3;
  sys.particles.add(0, 1, r, sphere_mass(2520.0, r), {0, 0, r + 1e-5}, {0, 0, -v});
  sys.walls.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0, -1, "floor"});
  opt.dt = 5e-7;
  opt.threads = 1;
  Simulation sim(std::move(sys), opt);
  sim.setup();
  sim.run(2000);
  EXPECT_NEAR(sim.particles().vel[0].z / v, 0.9, 0.0045);
}

namespace {

struct Cylindrical {
  double r, z, u_theta, v_r, w;
};

Cylindrical cylindrical(const Vec3& x, const Vec3& v) {
  const double r = std::hypot(x.x, x.y);
  const Vec3 er{x.x / r, x.y / r, 0}, et{-x.y / r, x.x / r, 0};
  return {r, x.z, dot(v, et), dot(v, er), v.z};
}

/// The sector of angle `theta` holding the particles `p`.
Simulation sector_system(double theta, Particles p) {
  System sys;
  EngineOptions opt;
  sys.particles = std::move(p);
  sys.model = make_preset("glass-soft").model;
  sys.domain.sector_angle = theta;
  sys.domain.sector_inner_radius = 0.06;  // the particles stay near r = 0.08 m
  opt.dt = 1e-6;
  opt.threads = 1;
  opt.skin = 2e-4;
  Simulation sim(std::move(sys), opt);
  return sim;
}

}  // namespace

TEST(Sector, ParticleCrossingAFaceKeepsCylindricalComponents) {
  const double theta = M_PI / 10;
  const double r0 = 0.08;
  // Starts just inside the face θ = Θ moving forward in θ, with a radial and a vertical part.
  const double th0 = theta - 2e-4 / r0;
  const Vec3 x0{r0 * std::cos(th0), r0 * std::sin(th0), 0.01};
  const Vec3 et{-std::sin(th0), std::cos(th0), 0}, er{std::cos(th0), std::sin(th0), 0};
  const double m = sphere_mass(2520.0, 1e-3);
  Particles p;
  p.add(0, 0, 1e-3, m, x0, 0.5 * et + 0.1 * er + Vec3{0, 0, 0.05}, {3, -2, 7});
  Simulation sim = sector_system(theta, std::move(p));
  sim.setup();
  bool crossed = false;
  for (int s = 0; s < 4000 && !crossed; ++s) {
    const Vec3 x = sim.particles().pos[0], v = sim.particles().vel[0];
    sim.step();
    const Vec3 predicted = x + sim.dt() * v;  // free flight
    const Vec3 now = sim.particles().pos[0];
    if (norm(now - predicted) > 1e-9) {
      crossed = true;
      const Cylindrical a = cylindrical(predicted, v), b = cylindrical(now, sim.particles().vel[0]);
      EXPECT_NEAR(b.r, a.r, 1e-14);
      EXPECT_NEAR(b.z, a.z, 1e-14);
      EXPECT_NEAR(b.u_theta, a.u_theta, 1e-13);
      EXPECT_NEAR(b.v_r, a.v_r, 1e-13);
      EXPECT_NEAR(b.w, a.w, 1e-13);
      EXPECT_NEAR(norm(sim.particles().omega[0]), norm(Vec3{3, -2, 7}), 1e-12);
      const double th = std::atan2(now.y, now.x);
      EXPECT_GE(th, 0.0);
      EXPECT_LT(th, theta);
    }
  }
  EXPECT_TRUE(crossed);
}

TEST(Sector, PairAcrossFaceFeelsTheSameForceAsInside) {
  // Two overlapping spheres on either side of the face θ = 0 evolve exactly like the same pair
  // rotated into the middle of the sector (up to the rotation).
  const double theta = M_PI / 10, r0 = 0.08, turn = theta / 2;
  const double m = sphere_mass(2520.0, 1e-3);
  const Vec3 xa{r0, 0.8e-3, 0.01}, xb{r0 + 0.3e-3, -0.9e-3, 0.0104};
  const Vec3 va{0.01, -0.05, 0.02}, vb{-0.02, 0.03, 0.0}, wa{5, 1, -3}, wb{-2, 4, 1};
  const double c = std::cos(turn), s = std::sin(turn);
  auto wrap_b = [&](const Vec3& x) { return rotate_z(x, std::cos(theta), std::sin(theta)); };
  Particles pa, pi;
  pa.add(0, 0, 1e-3, m, xa, va, wa);
  pa.add(1, 0, 1e-3, m, wrap_b(xb), wrap_b(vb), wrap_b(wb));  // b lives at θ ≈ Θ
  pi.add(0, 0, 1e-3, m, rotate_z(xa, c, s), rotate_z(va, c, s), rotate_z(wa, c, s));
  pi.add(1, 0, 1e-3, m, rotate_z(xb, c, s), rotate_z(vb, c, s), rotate_z(wb, c, s));
  Simulation across = sector_system(theta, std::move(pa)), inside = sector_system(theta, std::move(pi));
  across.setup();
  inside.setup();
  ASSERT_GT(norm(across.particles().force[0]), 1e-4);  // they really interact
  for (int step = 0; step < 200; ++step) {
    const Vec3 fa = rotate_z(across.particles().force[0], c, s);
    EXPECT_NEAR(norm(fa - inside.particles().force[0]), 0.0, 1e-9 * norm(inside.particles().force[0]));
    const Vec3 ta = rotate_z(across.particles().torque[0], c, s);
    EXPECT_NEAR(norm(ta - inside.particles().torque[0]), 0.0, 1e-9 * norm(inside.particles().torque[0]) + 1e-18);
    across.step();
    inside.step();
  }
}
