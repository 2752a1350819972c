// The phases of a run (RUN_DIR/phases.json): a split-bottom run records its pour, the settle time
// and the shear start (equal to the settle time of the same fill settled on its own), keeps the
// record consistent across stop and resume, and a chute records its shear start at t = 0.
// `demix analyze RUN` then skips the pour unless --from is given, and says so on stderr.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

#include "../support/cli.hpp"
#include "../support/temp_path.hpp"
#include "demix/analysis/readers.hpp"
#include "demix/io/phases.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"
#include "demix/scenario/filling.hpp"

namespace fs = std::filesystem;
using namespace demix;
using demix::test_support::run_demix;
using demix::test_support::slurp;

namespace {

constexpr const char* kCell = R"([run]
scenario = "parallel_split_bottom"
duration = 0.01
dt = 1e-5
threads = 1
[contact]
preset = "glass-soft"
[parallel_split_bottom]
length = 0.010
width = 0.020
fill_height = 0.008
speed = 0.05
[filling]
kinetic_energy = 1e-10
min_time = 0.03
[output]
thermo_interval = 0.005
snapshot_interval = 0.0025
)";

constexpr const char* kChute = R"([run]
scenario = "chute"
duration = 0.004
dt = 1e-5
threads = 1
expected_impact_speed = 0.5  # a short run from rest (the chute default, 7.5 m/s, is a steady loose flow)
[contact]
preset = "glass-soft"
[chute]
depth = 0.020
width = 0.050
length = 0.012
[output]
thermo_interval = 0.001
snapshot_interval = 0.001
)";

RunConfig config(const fs::path& dir, const char* text) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "run.toml") << text;
  return load_run_config((dir / "run.toml").string());
}

int run(const RunConfig& c, const fs::path& out, std::int64_t stop_at = -1) {
  RunOptions o;
  o.out_dir = out.string();
  o.quiet = true;
  o.stop_at_step = stop_at;
  return execute_run(c, o);
}

int resume(const fs::path& out, std::int64_t stop_at = -1) {
  RunOptions o;
  o.out_dir = out.string();
  o.quiet = true;
  o.stop_at_step = stop_at;
  return resume_run(o);
}

/// "demix analyze: N frames (...)" → N; -1 if absent.
int frames_in(const std::string& err) {
  // (No <regex>: GCC 12 warns falsely inside it in the sanitizer build, and warnings are errors.)
  const std::string key = "demix analyze: ";
  for (std::size_t at = err.find(key); at != std::string::npos; at = err.find(key, at + 1)) {
    std::size_t end = at + key.size();
    while (end < err.size() && std::isdigit(static_cast<unsigned char>(err[end]))) ++end;
    if (end > at + key.size() && err.compare(end, 7, " frames") == 0) return std::stoi(err.substr(at + key.size()));
  }
  return -1;
}

}  // namespace

TEST(Phases, SplitBottomRecordsTheSettleTimeAsShearStartAndAnalysisSkipsThePour) {
  const fs::path dir = demix::test_support::unique_temp_path("demix-test-phases-cell");
  const RunConfig c = config(dir, kCell);
  ASSERT_EQ(run(c, dir / "out"), 0);

  // The same fill settled on its own, by the library's settling protocol (filling.hpp).
  System sys;
  EngineOptions opt;
  build_system(c, sys, opt);
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  const SettleResult settled = settle(sim, c.settle);
  ASSERT_GE(settled.time, 0.03 - 1e-12);

  const std::optional<RunPhases> p = read_phases((dir / "out").string());
  ASSERT_TRUE(p);
  EXPECT_EQ(p->scenario, "parallel_split_bottom");
  EXPECT_EQ(p->phase, "shearing");
  ASSERT_TRUE(p->fill && p->settled && p->shear);
  EXPECT_EQ(p->fill->time, 0.0);
  EXPECT_EQ(p->fill->step, 0);
  EXPECT_EQ(p->settled->time, settled.time);
  EXPECT_EQ(p->settled->step, settled.steps);
  EXPECT_EQ(p->settle_kinetic_energy, settled.kinetic_energy_per_particle);
  EXPECT_LT(p->settle_kinetic_energy, 1e-10);
  EXPECT_EQ(p->shear->time, settled.time);
  EXPECT_EQ(p->shear->step, settled.steps);
  // The run ends `duration` after the shear start.
  const analysis::Dataset d = analysis::read_snapshots((dir / "out/snapshots.h5").string());
  EXPECT_EQ(d.frames.back().step - p->shear->step, std::llround(c.duration / c.dt));
  // Frames: the pour at t = 0, the settled state at the shear start, then every 2.5 ms of shear.
  int before = 0, sheared = 0;
  for (const auto& f : d.frames) (f.time < p->shear->time ? before : sheared) += 1;
  EXPECT_EQ(before, 1);
  EXPECT_EQ(sheared, 5);
  EXPECT_EQ(d.frames[1].time, p->shear->time);

  // demix analyze RUN: the sheared frames only, with one line naming the shear start.
  const std::string bin = DEMIX_BINARY;
  const std::string common = " --axis y --bins 4 --range -0.01 0.01 --out " + (dir / "p.csv").string();
  std::string err;
  ASSERT_EQ(run_demix(bin, "analyze " + (dir / "out").string() + common, dir, err), 0) << err;
  EXPECT_EQ(frames_in(err), sheared) << err;
  std::ostringstream t;
  t << "shear start t = " << std::setprecision(9) << p->shear->time << " s (step " << p->shear->step << ")";
  EXPECT_NE(err.find(t.str()), std::string::npos) << err;
  // The same through snapshots.h5; an explicit --from overrides (0: the pour too).
  ASSERT_EQ(run_demix(bin, "analyze " + (dir / "out/snapshots.h5").string() + common, dir, err), 0) << err;
  EXPECT_EQ(frames_in(err), sheared) << err;
  ASSERT_EQ(run_demix(bin, "analyze " + (dir / "out").string() + common + " --from 0", dir, err), 0) << err;
  EXPECT_EQ(frames_in(err), before + sheared) << err;
  EXPECT_EQ(err.find("shear start"), std::string::npos) << err;
  // Space-time maps start at the shear start.
  ASSERT_EQ(run_demix(bin, "analyze " + (dir / "out").string() + common + " --window 0.005", dir, err), 0) << err;
  const std::vector<double> tw = test_support::csv_column(dir / "p.csv", "t");
  ASSERT_FALSE(tw.empty());
  EXPECT_NEAR(tw.front(), p->shear->time + 0.0025, 1e-12);
  // A --to before the shear start needs an explicit --from.
  EXPECT_EQ(run_demix(bin, "analyze " + (dir / "out").string() + common + " --to 0.01", dir, err), 2);
  EXPECT_NE(err.find("before the shear start"), std::string::npos) << err;
  // A subcommand reads the same window.
  ASSERT_EQ(run_demix(bin,
                      "analyze index " + (dir / "out").string() + " --species 2mm --bins 4 --range -0.01 0.01 --out " +
                          (dir / "i.csv").string(),
                      dir, err),
            0)
      << err;
  EXPECT_NE(err.find(t.str()), std::string::npos) << err;
  const std::vector<double> ti = test_support::csv_column(dir / "i.csv", "time");
  EXPECT_EQ(ti.size(), static_cast<std::size_t>(sheared));
  for (double time : ti) EXPECT_GE(time, p->shear->time - 1e-12);  // (as printed)

  // A run without the record (an older demix) reads every frame; a damaged one is bad input.
  fs::remove(dir / "out/phases.json");
  ASSERT_EQ(run_demix(bin, "analyze " + (dir / "out").string() + common, dir, err), 0) << err;
  EXPECT_EQ(frames_in(err), before + sheared) << err;
  std::ofstream(dir / "out/phases.json") << "{\"format\": \"demix-phases\", \"shear_start\": 3}";
  EXPECT_EQ(run_demix(bin, "analyze " + (dir / "out").string() + common, dir, err), 2);
  EXPECT_NE(err.find("phases.json"), std::string::npos) << err;
  fs::remove_all(dir);
}

TEST(Phases, ResumeKeepsTheRecordConsistent) {
  const fs::path dir = demix::test_support::unique_temp_path("demix-test-phases-resume");
  const RunConfig c = config(dir, kCell);
  ASSERT_EQ(run(c, dir / "straight"), 0);
  const std::string straight = slurp(dir / "straight/phases.json");
  const RunPhases done = *read_phases((dir / "straight").string());

  // Stopped while the fill settles: the record says so.
  const fs::path out = dir / "stopped";
  const std::int64_t early = done.shear->step / 2;
  ASSERT_EQ(run(c, out, early), kRunStopped);
  RunPhases p = *read_phases(out.string());
  EXPECT_EQ(p.phase, "settling");
  EXPECT_TRUE(p.fill);
  EXPECT_FALSE(p.settled);
  EXPECT_FALSE(p.shear);
  // A run that went on past its checkpoint (here: the finished run's record) and was killed is
  // rolled back to the checkpoint by resume, with its other outputs.
  fs::copy_file(dir / "straight/phases.json", out / "phases.json", fs::copy_options::overwrite_existing);
  ASSERT_EQ(resume(out, early), kRunStopped);
  p = *read_phases(out.string());
  EXPECT_EQ(p.phase, "settling");
  EXPECT_FALSE(p.shear);
  // Stopped again in the shear, resumed to the end: the record is the one of the straight run.
  ASSERT_EQ(resume(out, done.shear->step + 300), kRunStopped);
  EXPECT_EQ(slurp(out / "phases.json"), straight);
  ASSERT_EQ(resume(out), 0);
  EXPECT_EQ(slurp(out / "phases.json"), straight);
  fs::remove_all(dir);
}

TEST(Phases, ChuteShearsFromTimeZero) {
  const fs::path dir = demix::test_support::unique_temp_path("demix-test-phases-chute");
  const RunConfig c = config(dir, kChute);
  ASSERT_EQ(run(c, dir / "out"), 0);
  const RunPhases p = *read_phases((dir / "out").string());
  EXPECT_EQ(p.scenario, "chute");
  EXPECT_EQ(p.phase, "shearing");
  EXPECT_FALSE(p.fill);
  EXPECT_FALSE(p.settled);
  ASSERT_TRUE(p.shear);
  EXPECT_EQ(p.shear->time, 0.0);
  EXPECT_EQ(p.shear->step, 0);
  std::string err;
  ASSERT_EQ(run_demix(DEMIX_BINARY,
                      "analyze " + (dir / "out").string() + " --axis y --bins 4 --range -0.02 0.02 --out " +
                          (dir / "p.csv").string(),
                      dir, err),
            0)
      << err;
  EXPECT_EQ(frames_in(err), 5) << err;  // t = 0, 1, 2, 3, 4 ms: all of them
  EXPECT_NE(err.find("shear start t = 0 s (step 0)"), std::string::npos) << err;
  fs::remove_all(dir);
}
