// Tangential contact history across contacts: a pair that separates and meets again starts its
// spring δ_t from zero [3.12] (the engine keeps the old list entry and only flags it as stale),
// and a run continued from a checkpoint taken between the two contacts agrees with one that
// never stopped.
#include <gtest/gtest.h>

#include <cmath>

#include "demix/contact/presets.hpp"
#include "demix/contact/time_step.hpp"
#include "demix/engine/simulation.hpp"

using namespace demix;

namespace {

constexpr double kRadius = 1e-3;  // m

/// Two equal glass spheres (soft preset), no gravity; sphere 0 approaches sphere 1 at 30° from
/// the line of centres, slow enough to stick for part of the contact (a loaded spring).
Simulation oblique_pair(Integrator integrator) {
  const Preset p = make_preset("glass-soft");
  System sys;
  EngineOptions opt;
  sys.model = p.model;
  opt.integrator = integrator;
  opt.threads = 1;
  const int species = find_species_by_diameter(p.model, 2 * kRadius);
  const double density =
      p.model.materials.at(static_cast<std::size_t>(p.model.species.at(static_cast<std::size_t>(species)).material))
          .density;
  const double m = sphere_mass(density, kRadius);
  const double speed = 0.2, angle = 30.0 * M_PI / 180.0;
  const double vn = speed * std::cos(angle), vt = speed * std::sin(angle);
  const double kn = p.model.pair_entry(species, species).kn;
  opt.dt = contact_duration_estimate(p.model.law, kn, 0.5 * m, vn) / 200.0;
  opt.skin = 0.5 * kRadius;  // the list entry outlives the separation
  sys.particles.add(0, species, kRadius, m, {0, 0, 0}, {vn, vt, 0});
  sys.particles.add(1, species, kRadius, m, {2 * kRadius + 1.5 * vn * opt.dt, 0, 0});
  Simulation sim(std::move(sys), opt);
  sim.setup();
  return sim;
}

/// A simulation of the particles `p` with the contact model and numerics of `sim` (one thread).
Simulation same_settings(const Simulation& sim, Particles p = {}) {
  System c_sys;
  EngineOptions c_opt;
  c_sys.model = sim.model();
  c_sys.particles = std::move(p);
  c_opt.integrator = sim.integrator();
  c_opt.dt = sim.dt();
  c_opt.skin = sim.options().skin;
  c_opt.threads = 1;
  return Simulation(std::move(c_sys), c_opt);
}

/// A new simulation of the same spheres in the state of `sim` (positions, velocities, spins), with
/// no contact history.
Simulation fresh_copy(const Simulation& sim) {
  const Particles& P = sim.particles();
  Particles q;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    q.add(P.id[i], P.species[i], P.radius[i], P.mass[i], P.pos[i], P.vel[i]);
    q.omega.back() = P.omega[i];
  }
  Simulation c = same_settings(sim, std::move(q));
  c.setup();
  return c;
}

void run_until_separated(Simulation& sim) {
  bool touched = false;
  for (int s = 0; s < 100000; ++s) {
    sim.step();
    const bool touching = sim.contact_count() > 0;
    if (touched && !touching) return;
    touched = touched || touching;
  }
  FAIL() << "the spheres did not separate";
}

class ContactHistory : public ::testing::TestWithParam<Integrator> {};

TEST_P(ContactHistory, SecondContactStartsFromAZeroSpring) {
  Simulation sim = oblique_pair(GetParam());
  // First contact: the spring is loaded while the spheres stick.
  double loaded = 0.0;
  for (int s = 0; s < 100000 && loaded == 0.0; ++s) {
    sim.step();
    loaded = norm(sim.spring_between(0, 1));
  }
  ASSERT_GT(loaded, 0.0);
  run_until_separated(sim);
  // RK4 resets a spring at the first stage after the separation (its last step's stages may still
  // have touched), velocity Verlet at once: one more step for both.
  sim.step();
  EXPECT_EQ(norm(sim.spring_between(0, 1)), 0.0) << "a separated pair reports no spring";
  // Turn both spheres around: they meet again, with other relative velocities.
  sim.edit_particles([](Particles& p) {
    for (std::size_t i = 0; i < 2; ++i) {
      p.vel[i] = -1.0 * p.vel[i];
      p.omega[i] = -0.5 * p.omega[i];
    }
  });
  Simulation ref = fresh_copy(sim);
  // Through the whole second contact both must agree: a spring left from the first contact
  // would change the tangential force from the first step on.
  bool touched = false;
  double max_spring = 0.0;
  for (int s = 0; s < 100000; ++s) {
    sim.step();
    ref.step();
    const Vec3 a = sim.spring_between(0, 1), b = ref.spring_between(0, 1);
    max_spring = std::max(max_spring, norm(b));
    ASSERT_LE(norm(a - b), 1e-9 * std::max(norm(b), 1e-12)) << "step " << s;
    for (std::size_t i = 0; i < 2; ++i) {
      ASSERT_LE(norm(sim.particles().vel[i] - ref.particles().vel[i]), 1e-12 * norm(ref.particles().vel[i])) << s;
      ASSERT_LE(norm(sim.particles().omega[i] - ref.particles().omega[i]),
                1e-12 * (norm(ref.particles().omega[i]) + 1.0))
          << s;
    }
    const bool touching = ref.contact_count() > 0;
    if (touched && !touching) break;
    touched = touched || touching;
  }
  EXPECT_TRUE(touched);
  EXPECT_GT(max_spring, 0.1 * loaded) << "the second contact loads its own spring";
}

TEST_P(ContactHistory, CheckpointBetweenContactsResumesBitForBit) {
  Simulation sim = oblique_pair(GetParam());
  run_until_separated(sim);
  sim.edit_particles([](Particles& p) {
    for (std::size_t i = 0; i < 2; ++i) p.vel[i] = -1.0 * p.vel[i];
  });
  // Resume a copy from the exported state: it has no stale flags, only settled springs.
  Simulation copy = same_settings(sim);
  copy.resume(sim.particles(), sim.export_state());
  for (int s = 0; s < 2000; ++s) {
    sim.step();
    copy.step();
    for (std::size_t i = 0; i < 2; ++i) {
      ASSERT_EQ(sim.particles().vel[i], copy.particles().vel[i]) << s;
      ASSERT_EQ(sim.particles().omega[i], copy.particles().omega[i]) << s;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, ContactHistory,
                         ::testing::Values(Integrator::velocity_verlet, Integrator::rk4));

}  // namespace
