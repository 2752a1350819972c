// Our LAMMPS-style dump is read back by the analysis reader exactly (17 significant digits),
// frame by frame, with the periodic box flags.
#include <gtest/gtest.h>

#include <filesystem>

#include "../support/systems.hpp"
#include "../support/temp_path.hpp"
#include "demix/analysis/readers.hpp"
#include "demix/io/lammps_dump_writer.hpp"

using namespace demix;

TEST(LammpsDump, RoundTripThroughTheAnalysisReader) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 4, 12e-3, 0.2, 10.0, 4);
  sys.domain.periodic = {true, true, false};
  sys.walls.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0, -1, "floor"});
  sys.gravity = {0, 0, -9.81};
  opt.dt = 2e-6;
  opt.threads = 1;
  Simulation sim(std::move(sys), opt);
  sim.setup();
  const std::filesystem::path dir = demix::test_support::unique_temp_path("demix-test-dump");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<Particles> states;
  {
    LammpsDumpWriter w(dir.string(), sim.domain());
    for (int f = 0; f < 3; ++f) {
      sim.run(200);
      w.write(sim.particles(), sim.step_count());
      states.push_back(sim.particles());
    }
    w.close();
  }
  ASSERT_TRUE(std::filesystem::exists(dir / "dump/part-00000.lammpstrj"));
  for (const auto& e : std::filesystem::directory_iterator(dir / "dump")) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path() << ": a temporary segment left behind";
  }
  const analysis::Dataset d = analysis::read_lammps_dump((dir / "dump/part-00000.lammpstrj").string(), {});
  ASSERT_EQ(d.frames.size(), 3u);
  EXPECT_TRUE(d.box.periodic[0] && d.box.periodic[1] && !d.box.periodic[2]);
  for (std::size_t f = 0; f < 3; ++f) {
    const analysis::Frame& fr = d.frames[f];
    const Particles& p = states[f];
    ASSERT_EQ(fr.size(), p.n_owned);
    EXPECT_EQ(fr.step, 200 * static_cast<long>(f + 1));
    for (std::size_t k = 0; k < fr.size(); ++k) {
      // The reader may order atoms by id; match by id.
      std::size_t i = 0;
      while (p.id[i] != fr.id[k]) ++i;
      EXPECT_EQ(fr.pos[k], p.pos[i]);
      EXPECT_EQ(fr.vel[k], p.vel[i]);
      EXPECT_EQ(fr.omega[k], p.omega[i]);
      EXPECT_EQ(fr.radius[k], p.radius[i]);
    }
  }
  std::filesystem::remove_all(dir);
}
