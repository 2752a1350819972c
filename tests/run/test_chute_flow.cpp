// Chute at <f> = 0.6, quick size (issue: scenarios, test 6): the flow reaches a steady mean
// velocity, and in steady state the walls (rough spheres + flat walls) carry the weight of the
// flowing particles: momentum balance within 2 %. Slow (several minutes): label "slow".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "demix/contact/presets.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/scenario/chute.hpp"

using namespace demix;

TEST(ChuteFlow, SteadyStateAndWallsCarryTheWeight) {
  System sys;
  EngineOptions opt;
  const Preset preset = make_preset("glass-soft");
  sys.model = preset.model;
  ChuteSpec spec;
  spec.depth_x = 0.020;
  spec.length_z = 0.025;
  spec.solids_fraction = 0.60;
  build_chute(spec, sys, preset.wall_material);
  opt.dt = 1e-5;
  opt.threads = 2;  // the slow tier runs on a quiet machine
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  const Particles& p = sim.particles();
  double mass = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) mass += p.is_free(i) ? p.mass[i] : 0.0;
  auto mean_vz = [&]() {
    double m = 0.0;
    for (std::size_t i = 0; i < p.n_owned; ++i) m += p.is_free(i) ? p.mass[i] * p.vel[i].z : 0.0;
    return m / mass;
  };
  sim.run(200000);  // 2 s of flow
  const double v1 = mean_vz();
  // Average the vertical force that the flowing particles exert on the walls over 1 s, and the
  // mean fall velocity over each half of that second.
  double wall_force = 0.0, v_half[2] = {0.0, 0.0};
  int samples = 0;
  for (int k = 0; k < 5000; ++k) {
    sim.run(20);
    v_half[k < 2500 ? 0 : 1] += mean_vz() / 2500.0;
    double f = 0.0;
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      if (!p.is_free(i)) f += p.force[i].z;  // on the rough spheres, from the flowing ones
    }
    for (const ContactRecord& c : sim.contacts()) {
      if (c.id_j < 0) f -= c.force.z;  // flat walls: reaction to the force on the particle
    }
    wall_force += f;
    ++samples;
  }
  wall_force /= samples;
  const double v2 = mean_vz();
  const double weight = mass * 9.81;
  // Momentum balance M dV/dt = −M g + F_walls holds at every instant; its time average over the
  // window checks the force bookkeeping, and in steady state it says: the walls carry the weight.
  const double expected = mass * (9.81 + (v2 - v1) / 1.0);
  std::printf(
      "chute: mean vz %.4f -> %.4f m/s over 1 s (half-second means %.4f, %.4f); wall force %.5e N, weight %.5e N, "
      "ratio %.4f; "
      "M (g + dV/dt) = %.5e N, ratio %.4f\n",
      v1, v2, v_half[0], v_half[1], -wall_force, weight, -wall_force / weight, expected, -wall_force / expected);
  EXPECT_LT(v2, -0.05);                            // it flows down
  EXPECT_NEAR(-wall_force / expected, 1.0, 0.02);  // momentum balance
  // Steady: the mean fall velocity of the second half-second within 2 % of the first. The means,
  // not the end snapshots v1 and v2: those fluctuate by about 3 % about the mean (−0.4536 and
  // −0.4679 m/s around half-second means of −0.4749 and −0.4762 m/s in one run).
  EXPECT_LT(std::fabs(v_half[1] - v_half[0]), 0.02 * std::fabs(v_half[1]));
  EXPECT_NEAR(-wall_force / weight, 1.0, 0.02);  // the walls carry the weight
}
