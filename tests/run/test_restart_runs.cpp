// Test 3 of the scenarios issue: for every scenario, N steps + checkpoint + `demix resume` + the
// remaining steps give the same run, bit for bit, as one uninterrupted run, with 1 and 2 threads;
// the split-bottom cells are interrupted both while the fill settles and while it is sheared.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../support/temp_path.hpp"
#include "demix/core/error.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"
#include "run_dir_checks.hpp"

namespace fs = std::filesystem;
using namespace demix;

namespace {

/// A small, fast version of a quick example (softened glass at dt = 1e-5 s; a settling criterion
/// that is met soon after min_time, so that both phases are covered in a few thousand steps).
RunConfig small_case(const std::string& scenario, int threads) {
  const std::string file = scenario == "experiment_cell" ? "circular_split_bottom" : scenario;
  RunConfig c = load_run_config(std::string(DEMIX_EXAMPLES_DIR) + "/quick/" + file + ".toml");
  c.threads = threads;
  c.dt = 1e-5;
  c.preset = "glass-soft";
  c.expected_impact_speed = 0.5;
  c.output.thermo_interval = 2e-4;
  c.output.snapshot_interval = 5e-4;
  c.output.contacts = true;
  c.output.lammps_dump = true;
  c.settle.min_time = 0.004;
  c.settle.check_interval = 5e-4;
  c.settle.kinetic_energy = 1.0;  // settled at the first test after min_time
  c.duration = 0.004;
  if (scenario == "chute") {
    c.spec<ChuteSpec>().length_z = 0.012;
  } else if (scenario == "parallel_split_bottom") {
    c.spec<ParallelSplitBottomSpec>().fill.height = 0.008;
    c.spec<ParallelSplitBottomSpec>().width_y = 0.03;
  } else if (scenario == "circular_split_bottom") {
    c.spec<CircularSplitBottomSpec>().fill.height = 0.008;
  } else {
    ExperimentCellSpec cell;
    cell.r_outer = 0.03;
    cell.r_split = 0.02;
    cell.fill = c.spec<CircularSplitBottomSpec>().fill;
    cell.fill.height = 0.006;
    c.scenario = cell;
  }
  return c;
}

struct Case {
  std::string scenario;
  int threads;
};

class RestartRuns : public ::testing::TestWithParam<Case> {};

TEST_P(RestartRuns, StopAndResumeEqualsOneRun) {
  const Case k = GetParam();
  const RunConfig c = small_case(k.scenario, k.threads);
  const fs::path root =
      demix::test_support::unique_temp_path("demix_restart_" + k.scenario + std::to_string(k.threads));
  fs::remove_all(root);
  RunOptions o;
  o.quiet = true;
  o.out_dir = (root / "straight").string();
  ASSERT_EQ(execute_run(c, o), 0);

  // Stopped twice: early (the fill is still settling for the split-bottom cells) and late
  // (in the shear), each time continued from the checkpoint in a fresh process state.
  const std::int64_t settle_steps = c.has_filling() ? std::llround(c.settle.min_time / c.dt) : 0;
  const std::int64_t total = settle_steps + std::llround(c.duration / c.dt);
  o.out_dir = (root / "stopped").string();
  o.stop_at_step = c.has_filling() ? settle_steps / 2 + 3 : total / 3 + 1;
  ASSERT_EQ(execute_run(c, o), kRunStopped);
  test::expect_readable_run_dir(o.out_dir);
  o.stop_at_step = total - total / 4 + 7;
  ASSERT_EQ(resume_run(o), kRunStopped);
  test::expect_readable_run_dir(o.out_dir);
  o.stop_at_step = -1;
  ASSERT_EQ(resume_run(o), 0);
  test::expect_readable_run_dir(o.out_dir);
  test::expect_same_run(root / "straight", o.out_dir);
  fs::remove_all(root);
}

INSTANTIATE_TEST_SUITE_P(EveryScenario, RestartRuns,
                         ::testing::Values(Case{"chute", 1}, Case{"chute", 2}, Case{"parallel_split_bottom", 1},
                                           Case{"parallel_split_bottom", 2}, Case{"circular_split_bottom", 1},
                                           Case{"circular_split_bottom", 2}, Case{"experiment_cell", 1},
                                           Case{"experiment_cell", 2}),
                         [](const auto& p) { return p.param.scenario + "_" + std::to_string(p.param.threads); });

TEST(RestartRuns, FinishedRunIsExtendedByResume) {
  RunConfig c = small_case("chute", 1);
  const fs::path root = demix::test_support::unique_temp_path("demix_restart_extend");
  fs::remove_all(root);
  RunOptions o;
  o.quiet = true;
  o.out_dir = (root / "straight").string();
  c.duration = 0.006;
  ASSERT_EQ(execute_run(c, o), 0);
  o.out_dir = (root / "extended").string();
  c.duration = 0.003;
  ASSERT_EQ(execute_run(c, o), 0);
  ASSERT_EQ(resume_run(o, 0.006), 0);
  // A finished run extended to the longer duration is the longer run, but for the frames and rows
  // that the end of the shorter one adds (its final state is written whatever the interval).
  const analysis::Dataset a = analysis::read_snapshots((root / "straight/snapshots.h5").string());
  const analysis::Dataset b = analysis::read_snapshots((root / "extended/snapshots.h5").string());
  ASSERT_EQ(a.frames.back().step, b.frames.back().step);
  for (std::size_t i = 0; i < a.frames.back().size(); ++i) {
    ASSERT_EQ(a.frames.back().pos[i].x, b.frames.back().pos[i].x);
    ASSERT_EQ(a.frames.back().vel[i].z, b.frames.back().vel[i].z);
  }
  EXPECT_EQ(load_run_config((root / "extended/config.toml").string()).duration, 0.006);
  fs::remove_all(root);
}

TEST(RestartRuns, NothingToResumeIsAClearError) {
  const fs::path root = demix::test_support::unique_temp_path("demix_restart_none");
  fs::remove_all(root);
  RunOptions o;
  o.quiet = true;
  o.out_dir = root.string();
  EXPECT_THROW(resume_run(o), InputError);  // not a run directory
  RunConfig c = small_case("chute", 1);
  o.stop_at_step = 10;
  ASSERT_EQ(execute_run(c, o), kRunStopped);
  // A damaged newest checkpoint is skipped in favour of an older one; with none valid, an error.
  for (const auto& e : fs::directory_iterator(root / "checkpoints")) fs::resize_file(e.path(), 100);
  o.stop_at_step = -1;
  try {
    resume_run(o);
    ADD_FAILURE() << "resumed from a truncated checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no valid checkpoint"), std::string::npos) << e.what();
  }
  fs::remove_all(root);
}

}  // namespace
