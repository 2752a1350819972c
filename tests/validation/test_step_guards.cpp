// Every step checks that the state is finite and that no overlap is beyond the engine's limit,
// and stops with the particle (or the pair), the step and the quantity named. A non-finite value
// set from outside between steps (by a library user) is caught at the next step, before it can
// reach a partner or the cell grid; a deep overlap is caught at the step where it happens.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "../support/systems.hpp"
#include "demix/core/error.hpp"

using namespace demix;

namespace {

Simulation dense_box(Integrator integrator, int threads) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 5, 14e-3, 0.3, 30.0, 21);
  sys.gravity = {0, 0, -9.81};
  opt.dt = 1e-6;
  opt.threads = threads;
  opt.integrator = integrator;
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  sim.run(200);
  return sim;
}

/// The message of the SimulationError of the next step ("" if it passes).
std::string next_step_error(Simulation& sim) {
  try {
    sim.step();
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(StepGuards, NonFiniteStateIsCaughtAtTheNextStepWithTheParticleNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (Integrator integ : {Integrator::velocity_verlet, Integrator::rk4}) {
    for (int threads : {1, 2}) {
      for (int which = 0; which < 3; ++which) {
        for (double value : {nan, inf, -inf}) {
          Simulation sim = dense_box(integ, threads);
          const std::size_t k = sim.particles().n_owned / 2;
          const std::int64_t id = sim.particles().id[k];
          const std::int64_t step = sim.step_count();
          sim.edit_particles([&](Particles& p) {
            std::vector<Vec3>& field = which == 0 ? p.pos : which == 1 ? p.vel : p.omega;
            field[k].y = value;
          });
          const std::string msg = next_step_error(sim);
          const char* quantity = which == 0 ? "position" : which == 1 ? "velocity" : "angular velocity";
          SCOPED_TRACE(std::string(quantity) + " " + std::to_string(value) + " threads " + std::to_string(threads) +
                       (integ == Integrator::rk4 ? " rk4" : " verlet"));
          EXPECT_TRUE(contains(msg, "particle " + std::to_string(id) + " has a non-finite")) << msg;
          EXPECT_TRUE(contains(msg, quantity)) << msg;
          EXPECT_TRUE(contains(msg, "at step " + std::to_string(step + 1))) << msg;
          // Caught before any partner took the value up: only this particle is non-finite.
          for (std::size_t i = 0; i < sim.particles().n_owned; ++i) {
            if (i == k) continue;
            const Vec3 &x = sim.particles().pos[i], &v = sim.particles().vel[i], &w = sim.particles().omega[i];
            ASSERT_TRUE(std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z + w.x + w.y + w.z))
                << "particle " << sim.particles().id[i];
          }
        }
      }
    }
  }
}

TEST(StepGuards, ANonFiniteInitialStateIsRefusedAtSetUp) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 3, 9e-3, 0.3, 30.0, 2);
  sys.particles.omega[4].z = std::numeric_limits<double>::quiet_NaN();
  opt.warn = [](const std::string&) {};
  try {
    Simulation sim(std::move(sys), opt);
    sim.setup();
    ADD_FAILURE() << "set-up accepted a non-finite angular velocity";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "particle 4 has a non-finite angular velocity")) << e.what();
  }
}

TEST(StepGuards, DeepOverlapStopsTheStepItHappensInWithThePairNamed) {
  // Two 2 mm spheres of softened glass closing at 20 m/s: the Hertz overlap would reach
  // (15 m_eff v² / (16 E* R_eff^½))^{2/5} = 0.31 R, beyond the limit of 0.2 R asked here.
  for (Integrator integ : {Integrator::velocity_verlet, Integrator::rk4}) {
    System sys;
    EngineOptions opt;
    sys.model = test_support::glass_model(0.9, 0.4);
    const double r = 1e-3;
    sys.particles.add(7, 0, r, sphere_mass(2520.0, r), {0, 0, 0}, {10.0, 0, 0});
    sys.particles.add(9, 0, r, sphere_mass(2520.0, r), {2 * r + 1e-5, 0, 0}, {-10.0, 0, 0});
    opt.dt = 1e-7;
    opt.integrator = integ;
    opt.threads = 1;
    opt.max_overlap_fraction = 0.2;
    opt.warn = [](const std::string&) {};
    Simulation sim(std::move(sys), opt);
    sim.setup();
    std::string msg;
    double deepest = 0.0;
    for (int s = 0; s < 4000 && msg.empty(); ++s) {
      msg = next_step_error(sim);
      if (msg.empty()) deepest = std::max(deepest, sim.max_overlap() / r);
    }
    EXPECT_TRUE(contains(msg, "particles 7 and 9")) << msg;
    EXPECT_TRUE(contains(msg, "of the smaller radius")) << msg;
    EXPECT_LE(deepest, 0.2);  // it stopped at the first step beyond the limit
    EXPECT_GT(deepest, 0.19);
  }
}

TEST(StepGuards, DeepWallOverlapIsNamed) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  const double r = 1e-3;
  sys.particles.add(3, 0, r, sphere_mass(2520.0, r), {0, 0, r + 1e-5}, {0, 0, -15.0});  // 0.3 R against a wall
  sys.walls.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0, -1, "floor"});
  opt.dt = 1e-7;
  opt.threads = 1;
  opt.max_overlap_fraction = 0.2;
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  std::string msg;
  for (int s = 0; s < 4000 && msg.empty(); ++s) msg = next_step_error(sim);
  EXPECT_TRUE(contains(msg, "particle 3 and wall 0")) << msg;
}
