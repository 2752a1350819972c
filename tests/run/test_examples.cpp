// Every run file under examples/ (quick and thesis) parses with the strict reader, names a
// scenario and a duration that make sense, and passes the time-step rule without a warning at the
// impact speed of its scenario; a user configuration that resolves its contacts poorly still warns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include "../support/temp_path.hpp"
#include "demix/contact/time_step.hpp"
#include "demix/core/error.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"

namespace fs = std::filesystem;
using namespace demix;

namespace {

std::vector<fs::path> example_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(DEMIX_EXAMPLES_DIR)) {
    if (e.path().extension() == ".toml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The system of `c` without its particles (the thesis cells hold up to 2e5).
Simulation build_dry(RunConfig c) {
  c.without_particles();
  return build_simulation(c);
}

/// A run file from `text` in a scratch directory.
RunConfig config(const std::string& name, const std::string& text) {
  const fs::path dir = demix::test_support::unique_temp_path("demix-test-examples");
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return load_run_config((dir / name).string());
}

}  // namespace

TEST(Examples, EveryRunFileParses) {
  std::set<std::string> scenarios;
  std::size_t files = 0;
  for (const fs::path& p : example_files()) {
    ++files;
    RunConfig c;
    EXPECT_NO_THROW(c = load_run_config(p.string())) << p;
    EXPECT_GT(c.duration, 0.0) << p;
    scenarios.insert(std::string(c.scenario_name()));
  }
  // Quick: chute and both split-bottom cells; thesis: 7 chutes, parallel, 2 circular, experiment.
  EXPECT_GE(files, 3u + 11u);
  for (const char* s : {"chute", "parallel_split_bottom", "circular_split_bottom", "experiment_cell"}) {
    EXPECT_EQ(scenarios.count(s), 1u) << s;
  }
}

TEST(Examples, EveryExamplePassesTheTimeStepRuleWithoutAWarning) {
  std::printf("%-48s %-9s %-8s %-6s %-6s limiting contact; impact speed from\n", "example", "dt", "v (m/s)", "steps",
              "warn<");
  for (const fs::path& p : example_files()) {
    const RunConfig c = load_run_config(p.string());
    Simulation sim = build_dry(c);
    std::string warning;
    ASSERT_NO_THROW(warning = check_run_time_step(c, sim)) << p;
    EXPECT_EQ(warning, "") << p;
    const ContactCase lim = shortest_contact_case(sim.model(), c.expected_impact_speed, run_species_roles(c, sim));
    std::printf("%-48s %-9g %-8.3g %-6.1f %-6g %s; %s\n", fs::relative(p, DEMIX_EXAMPLES_DIR).c_str(), c.dt,
                c.expected_impact_speed, lim.duration / c.dt, c.warn_steps, lim.describe(sim.model()).c_str(),
                c.impact_speed_basis.c_str());
  }
}

TEST(Examples, QuickExamplesGiveTheSameVerdictWithTheirParticles) {
  // The dry check (species roles from the scenario) is the one of the placed particles.
  for (const char* name : {"chute", "parallel_split_bottom", "circular_split_bottom"}) {
    RunConfig c = load_run_config(std::string(DEMIX_EXAMPLES_DIR) + "/quick/" + name + ".toml");
    c.warn_steps = 1e6;  // always a warning: compare its text
    Simulation dry = build_dry(c), full = build_simulation(c);
    ASSERT_GT(full.particles().n_owned, 0u);
    EXPECT_EQ(check_run_time_step(c, dry), check_run_time_step(c, full)) << name;
  }
}

TEST(Examples, UserConfigurationsThatResolvePoorlyStillWarn) {
  // The quick chute without the resolution it accepts: the generic 20 steps warn at its 8.4.
  std::ifstream in(std::string(DEMIX_EXAMPLES_DIR) + "/quick/chute.toml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto without = [&](const std::vector<std::string>& keys) {
    std::string out;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      bool drop = false;
      for (const std::string& k : keys) drop = drop || line.starts_with(k);
      if (!drop) out += line + "\n";
    }
    return out;
  };
  RunConfig c = config("user-chute.toml", without({"warn_steps_per_contact"}));
  Simulation sim = build_dry(c);
  const std::string w = check_run_time_step(c, sim);
  EXPECT_NE(w.find("warning: time step 9e-06 s resolves the shortest contact (2mm (R = 0.9 mm) on 2mm (R = 0.9 mm)"),
            std::string::npos)
      << w;
  EXPECT_NE(w.find("with 8.4 steps (< 20)"), std::string::npos) << w;
  EXPECT_NE(w.find("(impact speed 0.8 m/s: [run] expected_impact_speed)"), std::string::npos) << w;

  // Nor its measured impact speed: a chute of unknown regime is checked at the fast one (7.5 m/s)
  // and refused, naming the file and where the speed comes from.
  c = config("user-chute-2.toml", without({"warn_steps_per_contact", "expected_impact_speed"}));
  EXPECT_EQ(c.expected_impact_speed, 7.5);
  try {
    (void)check_run_time_step(c, sim);
    ADD_FAILURE() << "a chute at dt = 9e-6 s and 7.5 m/s was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("user-chute-2.toml: time step 9e-06 s"), std::string::npos) << what;
    EXPECT_NE(what.find("with only 5.4 steps"), std::string::npos) << what;
    EXPECT_NE(what.find("the fastest impacts measured in the chutes"), std::string::npos) << what;
    EXPECT_NE(what.find("[run] expected_impact_speed sets it"), std::string::npos) << what;
  }

  // A large impact speed set by the user: refused even at the example's limits.
  std::string fast_text = text;
  fast_text.replace(fast_text.find("expected_impact_speed = 0.8"), 27, "expected_impact_speed = 5.0");
  c = config("fast-chute.toml", fast_text);
  try {
    (void)check_run_time_step(c, sim);
    ADD_FAILURE() << "5 m/s at dt = 9e-6 s was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fast-chute.toml: time step"), std::string::npos) << what;
    EXPECT_NE(what.find("impact speed 5 m/s: [run] expected_impact_speed)"), std::string::npos) << what;
  }

  // A split-bottom cell driven fast: the scenario's own impact speed (2 V_s = 2 m/s) is refused.
  RunConfig fast = config("fast-cell.toml", R"([run]
scenario = "parallel_split_bottom"
duration = 1
dt = 1e-5
[parallel_split_bottom]
speed = 1.0
)");
  EXPECT_DOUBLE_EQ(fast.expected_impact_speed, 2.0);
  Simulation cell = build_dry(fast);
  try {
    (void)check_run_time_step(fast, cell);
    ADD_FAILURE() << "V_s = 1 m/s at dt = 1e-5 s was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the relative speed of the halves"), std::string::npos) << e.what();
  }
}

TEST(Examples, ScenarioImpactSpeeds) {
  // The pour of a split-bottom fill: the top of the loose pour (f_pour = 0.45) falls onto the bed
  // settled at f = 0.60 by (H − h_glued)(0.60/0.45 − 1), and lands at sqrt(2 g Δh).
  const RunConfig cell = config("cell.toml", R"([run]
scenario = "circular_split_bottom"
duration = 1
[circular_split_bottom]
fill_height = 0.032
omega = 0.15
)");
  EXPECT_NEAR(cell.expected_impact_speed, std::sqrt(2 * 9.81 * 0.030 / 3.0), 1e-12);
  EXPECT_NE(cell.impact_speed_basis.find("the pour's fall of 10 mm"), std::string::npos) << cell.impact_speed_basis;
  // A fast rotation: |Omega| R_s wins.
  const RunConfig fast = config("cell-fast.toml", R"([run]
scenario = "circular_split_bottom"
duration = 1
[circular_split_bottom]
omega = -10.0
)");
  EXPECT_NEAR(fast.expected_impact_speed, 10.0 * 0.121, 1e-12);
  // The chute: the fastest measured flow; a value in the file is kept.
  EXPECT_EQ(config("chute.toml", "[run]\nduration = 1\n").expected_impact_speed, 7.5);
  const RunConfig set = config("chute-set.toml", "[run]\nduration = 1\nexpected_impact_speed = 0.2\n");
  EXPECT_EQ(set.expected_impact_speed, 0.2);
  EXPECT_EQ(set.impact_speed_basis, "[run] expected_impact_speed");
}
