// The health checks of a run: a particle far outside the cell (also in a periodic sector, where
// the Cartesian box test does not apply), a non-finite state and a runaway overlap each stop the
// run with a message naming the particle and the likely cause; a sound system passes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "demix/core/error.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/health.hpp"
#include "demix/run/runner.hpp"

using namespace demix;

namespace {

Simulation build(const std::string& example) {
  RunConfig c = load_run_config(std::string(DEMIX_EXAMPLES_DIR) + "/quick/" + example + ".toml");
  c.fill()->height = 0.006;
  c.threads = 1;
  System sys;
  EngineOptions opt;
  build_system(c, sys, opt);
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  return sim;
}

/// The message of the SimulationError that check_health throws ("" if none).
std::string diagnosis(const Simulation& sim, double max_fraction = 0.2) {
  try {
    check_health(sim, measure(sim), max_fraction);
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

std::size_t first_free(const Simulation& sim) {
  std::size_t i = 0;
  while (!sim.particles().is_free(i)) ++i;
  return i;
}

}  // namespace

TEST(Health, SectorCellCatchesAParticleOutsideTheAnnulus) {
  Simulation sim = build("circular_split_bottom");
  ASSERT_TRUE(sim.domain().has_sector());
  EXPECT_EQ(diagnosis(sim), "");
  const std::size_t i = first_free(sim);
  const Vec3 x = sim.particles().pos[i];
  const double r = std::hypot(x.x, x.y);
  sim.edit_particles([&](Particles& p) { p.pos[i] = {x.x * 0.3 / r, x.y * 0.3 / r, x.z}; });  // r = 0.3 m, twice R_o
  const std::string msg = diagnosis(sim);
  EXPECT_NE(msg.find("particle " + std::to_string(sim.particles().id[i]) + " left the domain"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("r = 0.3 m"), std::string::npos) << msg;
  sim.edit_particles([&](Particles& p) { p.pos[i] = {x.x, x.y, 10.0}; });  // far above the cell
  EXPECT_NE(diagnosis(sim).find("left the domain"), std::string::npos);
}

TEST(Health, NonFiniteStateAndRunawayOverlapAreNamed) {
  Simulation sim = build("parallel_split_bottom");
  EXPECT_EQ(diagnosis(sim), "");
  const std::size_t i = first_free(sim);
  const Vec3 v = sim.particles().vel[i];
  sim.edit_particles([i](Particles& p) { p.vel[i].x = std::numeric_limits<double>::quiet_NaN(); });
  EXPECT_NE(diagnosis(sim).find("non-finite"), std::string::npos);
  sim.edit_particles([&](Particles& p) { p.vel[i] = v; });
  // The settled-in-place fill has overlaps far below 0.2 R; a limit below them is exceeded.
  const double rel = measure(sim).max_overlap_rel;
  if (rel > 0.0) {
    EXPECT_NE(diagnosis(sim, 0.5 * rel).find("an overlap reached"), std::string::npos);
  }
  EXPECT_EQ(diagnosis(sim, 0.2), "");
}
