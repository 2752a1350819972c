// Every run file under examples/ (quick and thesis) parses with the strict reader, and each
// names a scenario and a duration that make sense.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "demix/io/run_config.hpp"

namespace fs = std::filesystem;
using namespace demix;

TEST(Examples, EveryRunFileParses) {
  std::set<std::string> scenarios;
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(DEMIX_EXAMPLES_DIR)) {
    if (e.path().extension() != ".toml") continue;
    ++files;
    RunConfig c;
    EXPECT_NO_THROW(c = load_run_config(e.path().string())) << e.path();
    EXPECT_GT(c.duration, 0.0) << e.path();
    scenarios.insert(c.scenario);
  }
  // Quick: chute and both split-bottom cells; thesis: 7 chutes, parallel, 2 circular, experiment.
  EXPECT_GE(files, 3u + 11u);
  for (const char* s : {"chute", "parallel_split_bottom", "circular_split_bottom", "experiment_cell"}) {
    EXPECT_EQ(scenarios.count(s), 1u) << s;
  }
}
