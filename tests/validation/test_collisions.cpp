// Binary collisions simulated by the engine (SPEC §1.3–1.5): restitution, contact time, and the
// oblique-impact impulse relations of a sliding contact.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "demix/contact/collision.hpp"
#include "demix/contact/presets.hpp"
#include "demix/contact/time_step.hpp"
#include "demix/core/error.hpp"

using namespace demix;

namespace {

CollisionSetup pair_setup(const Preset& p, double d1, double d2, double v) {
  CollisionSetup c;
  c.species_1 = find_species_by_diameter(p.model, d1);
  c.species_2 = find_species_by_diameter(p.model, d2);
  c.radius_1 = 0.5 * d1;
  c.radius_2 = 0.5 * d2;
  c.speed = v;
  return c;
}

}  // namespace

class HeadOn : public ::testing::TestWithParam<Integrator> {};

TEST_P(HeadOn, RestitutionIndependentOfSpeedAndContactTimeMatchesHertz) {
  // Test 2: at >= 100 steps per contact, e within 0.5 % of the asked 0.9 at 0.01, 0.1 and 1 m/s,
  // contact duration within 3 % of 3.21 (m_eff/k_n)^{2/5} v^{-1/5}.
  for (const char* name : {"glass-soft", "glass-hard"}) {
    const Preset p = make_preset(name);
    for (auto [d1, d2] : {std::pair{2e-3, 2e-3}, std::pair{3e-3, 3e-3}, std::pair{2e-3, 3e-3}}) {
      for (double v : {0.01, 0.1, 1.0}) {
        CollisionSetup c = pair_setup(p, d1, d2, v);
        c.integrator = GetParam();
        c.steps_per_contact = 150;
        const CollisionResult r = simulate_collision(p.model, c);
        const PairEntry& e = p.model.pair_entry(c.species_1, c.species_2);
        const double tc = 3.21 * std::pow(e.m_eff / e.kn, 0.4) * std::pow(v, -0.2);
        EXPECT_GE(r.contact_time / r.dt, 100.0);
        EXPECT_NEAR(r.restitution, 0.9, 0.0045) << name << " " << d1 << "-" << d2 << " v=" << v;
        EXPECT_NEAR(r.contact_time / tc, 1.0, 0.03) << name << " " << d1 << "-" << d2 << " v=" << v;
        // Hertz: largest overlap of the undamped collision (5/4 m v²/k)^{2/5}, reduced by damping.
        const double dmax = std::pow(1.25 * e.m_eff * v * v / e.kn, 0.4);
        EXPECT_LT(r.max_overlap, dmax);
        EXPECT_GT(r.max_overlap, 0.9 * dmax);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, HeadOn, ::testing::Values(Integrator::velocity_verlet, Integrator::rk4));

TEST(Collisions, ProductionTimeStepErrors) {
  // SPEC §1.5: at dt = 1e-5 s (soft) and 1e-6 s (hard) a 2 mm pair is resolved with only
  // 8–13 steps; the restitution error is about 1 %. Both integrators agree within tolerance.
  std::printf("preset      v[m/s] integrator  steps  e        e-err    tc-err\n");
  for (auto [name, dt] : {std::pair{"glass-soft", 1e-5}, std::pair{"glass-hard", 1e-6}}) {
    const Preset p = make_preset(name);
    for (double v : {0.1, 0.3, 0.5}) {
      double e_by[2], steps = 0;
      for (Integrator in : {Integrator::velocity_verlet, Integrator::rk4}) {
        CollisionSetup c = pair_setup(p, 2e-3, 2e-3, v);
        c.dt = dt;
        c.integrator = in;
        c.min_steps = 5;  // measure below the engine's refusal threshold too
        const CollisionResult r = simulate_collision(p.model, c);
        const PairEntry& e = p.model.pair_entry(0, 0);
        const double tc = 3.21 * std::pow(e.m_eff / e.kn, 0.4) * std::pow(v, -0.2);
        std::printf("%-11s %5.2f  %-10s %6.1f  %.5f  %+.4f  %+.4f\n", name, v, in == Integrator::rk4 ? "rk4" : "verlet",
                    r.contact_time / dt, r.restitution, r.restitution / 0.9 - 1, r.contact_time / tc - 1);
        EXPECT_NEAR(r.restitution, 0.9, 0.9 * 0.03);
        e_by[in == Integrator::rk4] = r.restitution;
        steps = r.contact_time / dt;
      }
      // Where the engine accepts the step (>= 8 steps per contact) both schemes agree.
      if (steps >= 8.0) {
        EXPECT_NEAR(e_by[0], e_by[1], 0.01) << name << " v=" << v;
      }
    }
  }
}

namespace {

/// Test 5 quantities for an impact at angle theta (degrees from the normal).
CollisionResult oblique(const Preset& p, bool wall, double angle, double speed, double steps = 300) {
  CollisionSetup c = pair_setup(p, 2e-3, 2e-3, speed);
  c.wall = wall;
  c.wall_material = p.wall_material;
  c.angle_deg = angle;
  c.steps_per_contact = steps;
  return simulate_collision(p.model, c);
}

}  // namespace

TEST(Collisions, ObliqueImpactInGrossSlidingRegime) {
  // Test 5: for tan θ > 7/2 μ (1+e) the contact slides throughout; the impulse gives
  // Δv_t = μ (1+e) v_n and ω = 5 μ (1+e) v_n / (2R) for a sphere on a wall, half of both for
  // two equal spheres (m_eff = m/2). The relations assume a fixed normal; two spheres sliding
  // past each other turn their normal by ≈ v_t t_c / (2R) during contact, which changes v_n by a
  // fraction ≈ v_t² t_c / (2R v_n), so the impact is slow (2 mm/s) to keep that near 2e-3.
  const Preset p = make_preset("glass-soft");
  const double mu = 0.4;
  const double threshold = std::atan(3.5 * mu * 1.9) * 180 / M_PI;
  for (double angle : {72.0, 76.0, 80.0}) {
    ASSERT_GT(angle, threshold);
    const double speed = 0.002;
    const double vn = speed * std::cos(angle * M_PI / 180);
    const double R = 1e-3;
    const CollisionResult w = oblique(p, true, angle, speed);
    const double e = w.restitution;
    EXPECT_NEAR(w.tangential_velocity_change / (mu * (1 + e) * vn), 1.0, 0.01) << angle;
    EXPECT_NEAR(w.omega_after / (5 * mu * (1 + e) * vn / (2 * R)), 1.0, 0.01) << angle;
    const CollisionResult s = oblique(p, false, angle, speed);
    const double es = s.restitution;
    EXPECT_NEAR(s.tangential_velocity_change / (0.5 * mu * (1 + es) * vn), 1.0, 0.01) << angle;
    EXPECT_NEAR(s.omega_after / (5 * mu * (1 + es) * vn / (4 * R)), 1.0, 0.01) << angle;
  }
}

TEST(Collisions, ObliqueReboundConvergesBelowSlidingThreshold) {
  // Below the threshold the contact sticks for part of the time; the rebound depends on the
  // spring dynamics and must converge as dt shrinks (first order: the spring starts at the first
  // step inside the contact, not at the instant of first touch).
  const Preset p = make_preset("glass-soft");
  for (bool wall : {true, false}) {
    std::vector<double> beta;
    for (double steps : {200.0, 400.0, 800.0, 1600.0, 3200.0}) {
      const CollisionResult r = oblique(p, wall, 30.0, 0.2, steps);
      ASSERT_TRUE(r.tangential_restitution.has_value());
      beta.push_back(*r.tangential_restitution);
    }
    const double first_diff = std::fabs(beta[1] - beta[0]), last_diff = std::fabs(beta[4] - beta[3]);
    std::printf("%s: tangential restitution %.5f ... %.5f, successive differences %.2e -> %.2e\n",
                wall ? "wall" : "pair", beta[0], beta[4], first_diff, last_diff);
    EXPECT_LT(last_diff, 0.5 * first_diff);
    EXPECT_LT(last_diff, 1e-3);
    EXPECT_LT(beta[4], 0.0);  // sticking reverses less than a smooth sphere would (β > −1)
    EXPECT_GT(beta[4], -1.0);
  }
}

TEST(Collisions, RefusesUnresolvableTimeStep) {
  const Preset p = make_preset("glass-soft");
  CollisionSetup c = pair_setup(p, 2e-3, 2e-3, 0.5);
  c.dt = 1e-4;
  EXPECT_THROW(simulate_collision(p.model, c), InputError);
  c.dt = 0;
  c.radius_1 = -1e-3;
  EXPECT_THROW(simulate_collision(p.model, c), InputError);
}
