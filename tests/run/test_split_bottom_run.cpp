// `demix run` on a split-bottom cell: the fill settles first (thermo rows from t = 0), the shear
// then runs for `duration` from the settle time, and the resolved configuration keeps [filling].
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/temp_path.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"

namespace fs = std::filesystem;
using namespace demix;

TEST(SplitBottomRun, SettlesThenShearsForTheDuration) {
  const fs::path dir = demix::test_support::unique_temp_path("demix-test-split-run");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cfg = dir / "cell.toml";
  std::ofstream(cfg) << R"([run]
scenario = "parallel_split_bottom"
duration = 0.02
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
snapshot_interval = 0
)";
  const RunConfig c = load_run_config(cfg.string());
  RunOptions o;
  o.out_dir = (dir / "out").string();
  o.quiet = true;
  ASSERT_EQ(execute_run(c, o), 0);
  std::ifstream in(dir / "out" / "thermo.csv");
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> t, max_rel;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 12u);
    t.push_back(v[0]);
    max_rel.push_back(v[9]);
  }
  ASSERT_GE(t.size(), 3u);
  EXPECT_EQ(t.front(), 0.0);
  // The run ends `duration` after the settle time, which is at least min_time.
  const double settle_time = t.back() - 0.02;
  EXPECT_GE(settle_time, 0.03 - 1e-9);
  // Rows are strictly increasing in time (no duplicate row at the settle time).
  for (std::size_t k = 1; k < t.size(); ++k) EXPECT_GT(t[k], t[k - 1]);
  // The settled packing under shear keeps overlaps small (max overlap / radius).
  EXPECT_LT(max_rel.back(), 0.02);
  std::ifstream resolved(dir / "out" / "config.toml");
  std::stringstream text;
  text << resolved.rdbuf();
  EXPECT_NE(text.str().find("[filling]"), std::string::npos);
  EXPECT_NE(text.str().find("[parallel_split_bottom]"), std::string::npos);
  fs::remove_all(dir);
}
