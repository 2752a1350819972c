// The renderer reads what the engine's SnapshotWriter writes (not only files made in the
// imaging tests): every frame, species names, positions, radii and motion flags, as written.
#include <gtest/gtest.h>

#include <filesystem>

#include "../support/systems.hpp"
#include "../support/temp_path.hpp"
#include "demix/imaging/render.hpp"
#include "demix/io/snapshot_writer.hpp"

using namespace demix;

TEST(EngineSnapshots, RendererReadsWhatTheRunWrites) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 4, 12e-3, 0.2, 10.0, 8);
  sys.motions.push_back(Motion::at_rest());
  sys.particles.add(1000, 0, 1e-3, sphere_mass(2520.0, 1e-3), {6e-3, 6e-3, -1e-3}, {}, {}, 0);  // a glued bead
  sys.walls.planes.push_back({{0, 0, -2e-3}, {0, 0, 1}, 0, -1, "floor"});
  sys.gravity = {0, 0, -9.81};
  opt.dt = 2e-6;
  opt.threads = 1;
  Simulation sim(std::move(sys), opt);
  sim.setup();
  const std::filesystem::path dir = demix::test_support::unique_temp_path("demix-test-engine-snapshots");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<Particles> states;
  std::vector<double> times;
  {
    SnapshotWriter w(dir.string(), {"2mm", "3mm"});
    for (int f = 0; f < 2; ++f) {
      sim.run(100);
      w.write(sim, true);
      states.push_back(sim.particles());
      times.push_back(sim.time());
    }
    w.close();
  }
  const imaging::SnapshotFile file(dir / "snapshots.h5");
  ASSERT_EQ(file.frame_names().size(), 2u);
  EXPECT_EQ(file.species_names(), (std::vector<std::string>{"2mm", "3mm"}));
  for (std::size_t f = 0; f < 2; ++f) {
    const imaging::Snapshot s = file.read(f);
    const Particles& p = states[f];
    ASSERT_EQ(s.radius.size(), p.n_owned);
    EXPECT_EQ(s.time, times[f]);
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      EXPECT_EQ(s.species[i], p.species[i]);
      EXPECT_EQ(s.radius[i], p.radius[i]);
      EXPECT_EQ(s.position[i][0], p.pos[i].x);
      EXPECT_EQ(s.position[i][2], p.pos[i].z);
      EXPECT_EQ(s.motion[i], p.motion[i]);
    }
  }
  std::filesystem::remove_all(dir);
}
