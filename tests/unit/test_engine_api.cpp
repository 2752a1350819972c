// The engine's interface (engine/simulation.hpp, engine/system.hpp): the system description is
// validated once, by setup(), and read-only afterwards; the changes between steps are named
// methods that do what they say.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "../support/systems.hpp"
#include "demix/core/error.hpp"
#include "demix/engine/simulation.hpp"

using namespace demix;

namespace {

constexpr double kDt = 2e-6;      // s: 42 steps per shortest contact, no warning
constexpr double kSpeed = 0.1;    // m/s, of motion group 0
constexpr double kDrift = 0.2;    // m/s, of the free sphere
constexpr double kRadius = 1e-3;  // m

/// A free sphere in free flight along y (no gravity), a prescribed sphere of motion group 0
/// translating at kSpeed along x from `start_time`, and a floor moving with the same motion; all
/// far apart (no contacts).
Simulation spheres_and_moving_floor(double start_time) {
  System sys;
  sys.model = test_support::glass_model(0.9, 0.4);
  Motion m = Motion::translating({kSpeed, 0, 0});
  m.start_time = start_time;
  sys.motions.push_back(m);
  const double mass = sphere_mass(2520.0, kRadius);
  sys.particles.add(0, 0, kRadius, mass, {0, 0, 0}, {0, kDrift, 0});
  sys.particles.add(1, 0, kRadius, mass, {0.05, 0, 0}, {}, {}, 0);
  sys.walls.planes.push_back({{0, 0, -0.01}, {0, 0, 1}, 0, 0, "moving floor"});
  EngineOptions opt;
  opt.dt = kDt;
  opt.threads = 1;
  return Simulation(std::move(sys), opt);
}

template <class T>
constexpr bool kReadOnly = std::is_const_v<std::remove_reference_t<T>>;

}  // namespace

TEST(EngineApi, TheDescriptionIsReadOnly) {
  // No accessor hands out a mutable reference to the description or the engine's arrays.
  static_assert(kReadOnly<decltype(std::declval<Simulation&>().particles())>);
  static_assert(kReadOnly<decltype(std::declval<Simulation&>().model())>);
  static_assert(kReadOnly<decltype(std::declval<Simulation&>().walls())>);
  static_assert(kReadOnly<decltype(std::declval<Simulation&>().motions())>);
  static_assert(kReadOnly<decltype(std::declval<Simulation&>().domain())>);
  static_assert(kReadOnly<decltype(std::declval<Simulation&>().options())>);
  static_assert(std::is_same_v<decltype(std::declval<Simulation&>().gravity()), Vec3>);
  Simulation sim = spheres_and_moving_floor(0.0);
  EXPECT_EQ(sim.particles().n_owned, 2u);
  EXPECT_EQ(sim.dt(), kDt);
  EXPECT_EQ(sim.options().threads, 1);
}

TEST(EngineApi, ValidationHappensAtSetupNotAtConstruction) {
  System sys;
  sys.model = test_support::glass_model(0.9, 0.4);
  sys.particles.add(0, 7, kRadius, 1e-5, {});  // species 7 does not exist
  Simulation sim(std::move(sys), EngineOptions{});
  try {
    sim.setup();
    ADD_FAILURE() << "a particle of a species that does not exist was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 0 has species 7"), std::string::npos) << e.what();
  }
}

TEST(EngineApi, AScheduledMotionHoldsUntilItsStartThenMovesParticlesAndWalls) {
  Simulation sim = spheres_and_moving_floor(0.0);
  sim.schedule_motion_start(0, std::numeric_limits<double>::infinity());  // held
  sim.setup();
  sim.run(100);
  const auto prescribed = [&] { return sim.particles().pos[static_cast<std::size_t>(sim.local_index(1))]; };
  EXPECT_EQ(prescribed().x, 0.05);
  EXPECT_EQ(sim.walls().planes[0].point.x, 0.0);
  const double t0 = sim.time();
  sim.schedule_motion_start(0, t0);
  EXPECT_EQ(sim.motions()[0].start_time, t0);
  sim.run(100);
  const double moved = kSpeed * (sim.time() - t0);  // 1e-4 m
  EXPECT_NEAR(prescribed().x, 0.05 + moved, 1e-15);
  EXPECT_NEAR(sim.walls().planes[0].point.x, moved, 1e-15);     // walls() is the current pose
  EXPECT_THROW(sim.schedule_motion_start(1, 0.0), InputError);  // only one motion
}

TEST(EngineApi, AnEditOfTheParticlesActsFromTheNextStep) {
  // Free flight there and back: turning the velocity around brings the sphere back to its start.
  Simulation sim = spheres_and_moving_floor(0.0);
  sim.setup();
  sim.run(100);
  const auto free_sphere = [&] { return static_cast<std::size_t>(sim.local_index(0)); };
  EXPECT_NEAR(sim.particles().pos[free_sphere()].y, kDrift * 100 * kDt, 1e-15);
  sim.edit_particles([&](Particles& p) { p.vel[free_sphere()] = -1.0 * p.vel[free_sphere()]; });
  sim.run(100);
  EXPECT_NEAR(sim.particles().pos[free_sphere()].y, 0.0, 1e-15);
  EXPECT_EQ(sim.particles().vel[free_sphere()].y, -kDrift);
  // Rows belong to the engine: an edit may not add or remove any.
  EXPECT_THROW(sim.edit_particles([](Particles& p) { p.add(99, 0, kRadius, 1e-5, {1, 1, 1}); }), std::logic_error);
}

TEST(EngineApi, ResumeIsOnlyForAnEngineNotYetSetUp) {
  Simulation sim = spheres_and_moving_floor(0.0);
  sim.setup();
  sim.run(10);
  Particles saved = sim.particles();
  saved.drop_ghosts();
  EXPECT_THROW(sim.resume(saved, sim.export_state()), InputError);
  // A fresh engine of the same description resumes from the saved rows and continues.
  Simulation resumed = spheres_and_moving_floor(0.0);
  resumed.resume(saved, sim.export_state());
  sim.run(10);
  resumed.run(10);
  for (std::int64_t id : {0, 1}) {
    EXPECT_EQ(sim.particles().pos[static_cast<std::size_t>(sim.local_index(id))],
              resumed.particles().pos[static_cast<std::size_t>(resumed.local_index(id))]);
  }
}
