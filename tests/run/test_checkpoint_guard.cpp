// A checkpoint is what a run falls back to: none is ever written with a non-finite value, and a
// checkpoint that holds one (damaged on disk) is refused naming the particle and the quantity,
// set aside, and the run resumes from the last good one, which the run's new checkpoints do not
// rotate out.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "demix/core/error.hpp"
#include "demix/io/checkpoint.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"

namespace fs = std::filesystem;
using namespace demix;

namespace {

RunConfig small_chute() {
  RunConfig c = load_run_config(std::string(DEMIX_EXAMPLES_DIR) + "/quick/chute.toml");
  c.threads = 1;
  c.spec<ChuteSpec>().length_z = 0.012;
  c.spec<ChuteSpec>().width_y = 0.03;
  c.duration = 0.003;
  c.output.thermo_interval = 5e-4;
  c.output.snapshot_interval = 1e-3;
  c.output.checkpoint_interval = 5e-4;
  c.output.keep_checkpoints = 2;
  return c;
}

std::vector<fs::path> files_in(const fs::path& dir, const std::string& suffix) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().string().ends_with(suffix)) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Sets velocity[row].x of the checkpoint at `path` to NaN in place (an N × 3 dataset).
void poison_velocity(const fs::path& path, hsize_t row) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, "velocity", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  const hid_t space = H5Dget_space(d);
  const hsize_t start[2] = {row, 0}, count[2] = {1, 1};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t one = H5Screate_simple(2, count, nullptr);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, one, space, H5P_DEFAULT, &nan), 0);
  H5Sclose(one);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
}

std::int64_t id_at_row(const fs::path& path, hsize_t row) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, "id", H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  std::vector<std::int64_t> ids(n);
  H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return ids.at(row);
}

class CheckpointGuard : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demix_ckguard_" + std::to_string(getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(CheckpointGuard, NoCheckpointIsWrittenWithANonFiniteValue) {
  System sys;
  EngineOptions opt;
  RunConfig c = small_chute();
  build_system(c, sys, opt);
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  fs::create_directories(dir_);
  const fs::path path = dir_ / "step-000000000000.h5";
  std::size_t k = 0;
  while (!sim.particles().is_free(k)) ++k;
  sim.edit_particles([k](Particles& p) { p.omega[k].z = std::numeric_limits<double>::infinity(); });
  try {
    write_checkpoint(sim, path.string(), {});
    ADD_FAILURE() << "a checkpoint with an infinite angular velocity was written";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("particle " + std::to_string(sim.particles().id[k]) +
                                         " has a non-finite angular velocity"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(files_in(dir_, ".tmp").empty());
}

TEST_F(CheckpointGuard, ADamagedCheckpointIsSetAsideAndTheLastGoodOneResumes) {
  RunOptions o;
  o.out_dir = dir_.string();
  o.quiet = true;
  ASSERT_EQ(execute_run(small_chute(), o), 0);
  const fs::path ck = dir_ / "checkpoints";
  const std::vector<fs::path> before = files_in(ck, ".h5");
  ASSERT_EQ(before.size(), 2u);  // keep_checkpoints
  const fs::path newest = before.back();
  poison_velocity(newest, 17);
  const std::int64_t id = id_at_row(newest, 17);
  // Read back alone, the damaged checkpoint names the particle and the quantity.
  {
    System sys;
    EngineOptions opt;
    RunConfig dry = small_chute();
    dry.without_particles();
    build_system(dry, sys, opt);
    sys.particles = Particles{};
    opt.warn = [](const std::string&) {};
    try {
      Simulation sim(std::move(sys), opt);
      read_checkpoint(sim, newest.string());
      ADD_FAILURE() << "a checkpoint with a non-finite velocity was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("particle " + std::to_string(id) + " has a non-finite velocity"),
                std::string::npos)
          << e.what();
    }
  }
  // The run resumes from the older, good checkpoint, and goes on for as long again: its new
  // checkpoints rotate out neither the good one too early nor keep the damaged one in the rotation.
  ASSERT_EQ(resume_run(o, 0.006), 0);
  EXPECT_TRUE(fs::exists(newest.string() + ".damaged"));
  const std::vector<fs::path> after = files_in(ck, ".h5");
  ASSERT_EQ(after.size(), 2u);
  for (const fs::path& p : after) {
    System sys;
    EngineOptions opt;
    RunConfig dry = small_chute();
    dry.duration = 0.006;
    dry.without_particles();
    build_system(dry, sys, opt);
    sys.particles = Particles{};
    opt.warn = [](const std::string&) {};
    Simulation sim(std::move(sys), opt);
    EXPECT_NO_THROW(read_checkpoint(sim, p.string())) << p;
  }
  EXPECT_GT(after.back().filename().string(), newest.filename().string());  // the run got past it
}
