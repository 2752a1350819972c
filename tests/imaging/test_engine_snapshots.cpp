// The renderer reads what the engine's SnapshotWriter writes (not only files made in the
// imaging tests): every frame, species names, positions, radii and motion flags, as written; and
// the LAMMPS dump the engine writes of the same frames renders to the same images.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../support/systems.hpp"
#include "../support/temp_path.hpp"
#include "demix/analysis/readers.hpp"
#include "demix/imaging/render.hpp"
#include "demix/io/lammps_dump_writer.hpp"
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

// The frames of a run written both as snapshots.h5 and as a LAMMPS dump (LammpsDumpWriter, type =
// species + 1) render pixel for pixel alike: the top view in colour and the cut x = 6 mm.
TEST(EngineSnapshots, TheRunsLammpsDumpRendersLikeItsSnapshots) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 4, 12e-3, 0.2, 10.0, 8);
  opt.dt = 2e-6;
  opt.threads = 1;
  Simulation sim(std::move(sys), opt);
  sim.setup();
  const std::filesystem::path dir = demix::test_support::unique_temp_path("demix-test-engine-dump");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string dump_path;
  {
    SnapshotWriter w(dir.string(), {"2mm", "3mm"});
    LammpsDumpWriter d(dir.string(), sim.domain());
    for (int f = 0; f < 2; ++f) {
      sim.run(100);
      w.write(sim, true);
      d.write(sim.particles(), sim.step_count());
    }
    w.close();
    d.close();
    dump_path = d.segment_path(0);
  }
  const analysis::Dataset dump = analysis::read_lammps_dump(dump_path, {});
  ASSERT_EQ(dump.frames.size(), 2u);
  imaging::RenderOptions top;
  top.camera = imaging::Camera{10.0, 110.0, 8.0, 120, 120};
  top.colours = {{0, 0, 255}, {255, 128, 0}};
  imaging::RenderOptions cut = top;
  cut.view = imaging::View::section_x;
  cut.section_at = 6.0;
  int k = 0;
  for (const imaging::RenderOptions& o : {top, cut}) {
    const std::filesystem::path a = dir / ("ours" + std::to_string(k)), b = dir / ("dump" + std::to_string(k));
    ++k;
    ASSERT_EQ(imaging::render_run(dir, a, o, 1), 2);
    ASSERT_EQ(imaging::render_dataset(dump, b, o, 1), 2);
    for (const char* name : {"frame_000000.png", "frame_000001.png"}) {
      const cv::Mat x = cv::imread((a / name).string(), cv::IMREAD_COLOR), y = cv::imread((b / name).string());
      ASSERT_FALSE(x.empty());
      ASSERT_EQ(x.size, y.size);
      cv::Mat diff;
      cv::absdiff(x, y, diff);
      EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << a / name;
      EXPECT_GT(cv::countNonZero(x.reshape(1)), 1000) << a / name;  // particles of both kinds are seen
    }
  }
  std::filesystem::remove_all(dir);
}
