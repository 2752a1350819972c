// Strict run files: each bad configuration gives its message (file:line, what is allowed) and
// exit code 2, and creates no run directory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../support/cli.hpp"
#include "demix/core/error.hpp"
#include "demix/io/run_config.hpp"

namespace fs = std::filesystem;
using namespace demix;
using demix::test_support::run_demix;
using demix::test_support::shell_quote;

namespace {

const char* kGood = R"([run]
scenario = "chute"
duration = 0.01
dt = 1e-5
[contact]
preset = "glass-soft"
[mixture]
mass_fractions = [0.5, 0.5]
[chute]
depth = 0.010
length = 0.010
solids_fraction = 0.3
)";

const char* kGoodParallel = R"([run]
scenario = "parallel_split_bottom"
duration = 0.01
dt = 1e-6
[contact]
preset = "thesis-hard"
[parallel_split_bottom]
length = 0.021
fill_height = 0.012
[filling]
initial_condition = "mixed"
)";

const char* kGoodCircular = R"([run]
scenario = "circular_split_bottom"
duration = 0.01
[circular_split_bottom]
inner_radius = 0.095
sector_angle = 0.1
fill_height = 0.010
[filling]
kinetic_energy = 1e-10
)";

/// This process's own directory: ctest runs the tests of this file side by side.
fs::path config_dir() { return fs::temp_directory_path() / ("demix-test-config-" + std::to_string(getpid())); }

fs::path write_config(const std::string& name, const std::string& text) {
  const fs::path dir = config_dir();
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

struct BadCase {
  const char* name;
  std::string text;
  const char* expected;  // a fragment of the message
};

std::vector<BadCase> bad_cases() {
  const std::string g = kGood;
  const std::string par = kGoodParallel, cir = kGoodCircular;
  return {
      // Split-bottom cells and their filling.
      {"parallel_unknown_key", replace(par, "length = 0.021", "length = 0.021\nheight = 0.03"),
       "unknown key 'parallel_split_bottom.height'; allowed: length, width, speed, fill_height, solids_fraction, "
       "particle_count, gravity, glued_diameter_min, glued_diameter_max, glued_area_fraction"},
      {"parallel_negative_speed", replace(par, "length = 0.021", "length = 0.021\nspeed = -0.01"),
       "parallel_split_bottom.speed: value -0.01 is out of range"},
      {"parallel_glued_swapped", replace(par, "length = 0.021", "length = 0.021\nglued_diameter_min = 0.003"),
       "must not exceed glued_diameter_max"},
      {"parallel_unpackable_fill", replace(par, "length = 0.021", "length = 0.021\nsolids_fraction = 0.7"),
       "parallel_split_bottom.solids_fraction: value 0.7 is out of range"},
      {"parallel_too_narrow", replace(par, "length = 0.021", "length = 0.021\nwidth = 0.005"), "is too small"},
      {"parallel_fill_too_low", replace(par, "fill_height = 0.012", "fill_height = 0.003"),
       "leaves no room above the glued layer"},
      {"circular_split_outside", replace(cir, "inner_radius = 0.095", "inner_radius = 0.095\nsplit_radius = 0.2"),
       "must be below outer_radius"},
      {"circular_inner_beyond_split", replace(cir, "inner_radius = 0.095", "inner_radius = 0.125"),
       "must exceed inner_radius"},
      {"circular_sector_too_wide", replace(cir, "sector_angle = 0.1", "sector_angle = 4.0"),
       "circular_split_bottom.sector_angle: value 4 is out of range"},
      {"circular_sector_too_narrow", replace(cir, "sector_angle = 0.1", "sector_angle = 0.02"),
       "two interaction ranges"},
      {"circular_omega_type", replace(cir, "sector_angle = 0.1", "sector_angle = 0.1\nomega = \"fast\""),
       "circular_split_bottom.omega: expected a number"},
      {"experiment_bad_split",
       "[run]\nscenario = \"experiment_cell\"\nduration = 1\n[experiment_cell]\nsplit_radius = 0.2\n",
       "experiment_cell.split_radius: must be below outer_radius"},
      {"filling_unknown_condition", replace(par, "\"mixed\"", "\"striped\""),
       "'striped' is not known; allowed: mixed, overburden, layered"},
      {"filling_overburden_too_thick", replace(par, "\"mixed\"", "\"overburden\"\noverburden = 0.02"),
       "filling.overburden: 0.02 m is not below the fill"},
      {"filling_pour_denser",
       replace(replace(par, "\"mixed\"", "\"mixed\"\npour_solids_fraction = 0.55"), "fill_height = 0.012",
               "fill_height = 0.012\nsolids_fraction = 0.5"),
       "filling.pour_solids_fraction: 0.55 exceeds"},
      {"filling_times_swapped", replace(cir, "kinetic_energy = 1e-10", "min_time = 2\nmax_time = 1"),
       "filling.min_time: must not exceed max_time"},
      {"filling_negative_energy", replace(cir, "kinetic_energy = 1e-10", "kinetic_energy = -1"),
       "filling.kinetic_energy: value -1 is out of range"},
      {"filling_count_with_layers",
       replace(replace(par, "\"mixed\"", "\"layered\""), "fill_height = 0.012",
               "fill_height = 0.012\nparticle_count = 100"),
       "particle_count is given"},
      {"filling_in_chute", g + "[filling]\nkinetic_energy = 1e-10\n",
       "unknown key 'filling'; allowed: run, contact, mixture, chute, output"},
      {"chute_table_in_parallel", par + "[chute]\ndepth = 0.01\n",
       "unknown key 'chute'; allowed: run, contact, mixture, parallel_split_bottom, filling, output"},
      // The chute and the common tables.
      {"unknown_key", replace(g, "dt = 1e-5", "dt = 1e-5\ntimestep = 1e-5"),
       "unknown key 'run.timestep'; allowed: scenario, duration, dt, integrator, threads, seed, skin, "
       "expected_impact_speed, warn_steps_per_contact, min_steps_per_contact"},
      {"unknown_table", g + "[chutes]\nwidth = 0.05\n",
       "unknown key 'chutes'; allowed: run, contact, mixture, chute, output"},
      {"unknown_scenario", replace(g, "\"chute\"", "\"hopper\""), "'hopper' is not known; allowed: chute"},
      {"missing_duration", replace(g, "duration = 0.01\n", ""), "run.duration: missing required value"},
      {"wrong_type", replace(g, "dt = 1e-5", "dt = \"small\""), "run.dt: expected a number"},
      {"negative_dt", replace(g, "dt = 1e-5", "dt = -1e-5"), "run.dt: value -1e-05 is out of range"},
      {"negative_duration", replace(g, "duration = 0.01", "duration = -1"), "run.duration: value -1 is out of range"},
      {"unknown_preset", replace(g, "glass-soft", "glass-medium"), "'glass-medium' is not known"},
      {"fraction_above_one", replace(g, "[0.5, 0.5]", "[1.5, -0.5]"),
       "mixture.mass_fractions: element 1.5 is out of range"},
      {"fractions_not_summing", replace(g, "[0.5, 0.5]", "[0.5, 0.4]"), "add up to 0.9"},
      {"fraction_count", replace(g, "[0.5, 0.5]", "[1.0]"), "1 values for 2 species"},
      {"negative_diameter", replace(g, "[mixture]", "[mixture]\ndiameters = [-0.002, 0.003]"),
       "mixture.diameters: element -0.002"},
      {"table_species",
       replace(replace(g, "glass-soft", "thesis-soft"), "[mixture]", "[mixture]\ndiameters = [0.002, 0.004]"),
       "not a species of the published table"},
      {"polydispersity", replace(g, "[mixture]", "[mixture]\npolydispersity = 0.9"),
       "mixture.polydispersity: value 0.9"},
      {"unpackable_fraction", replace(g, "solids_fraction = 0.3", "solids_fraction = 0.7"),
       "chute.solids_fraction: value 0.7 is out of range"},
      {"unknown_fraction_convention",
       replace(g, "solids_fraction = 0.3", "solids_fraction = 0.3\nfraction_convention = \"box\""),
       "chute.fraction_convention: 'box' is not known; allowed: dissertation, free_slab"},
      {"too_narrow_for_dissertation",
       replace(g, "depth = 0.010",
               "depth = 0.010\nwidth = 0.007\nrough_offset_min = 0\nrough_offset_max = 0\nrough_diameter = 0.0001"),
       "chute.width: 0.007 m leaves no room for the slab"},
      {"negative_size", replace(g, "depth = 0.010", "depth = -0.01"), "chute.depth: value -0.01 is out of range"},
      {"offsets_swapped", g + "rough_offset_min = 0.003\nrough_offset_max = 0.001\n",
       "must not exceed rough_offset_max"},
      {"bad_integrator", replace(g, "dt = 1e-5", "dt = 1e-5\nintegrator = \"euler\""), "allowed: verlet, rk4"},
      {"bad_threads", replace(g, "dt = 1e-5", "dt = 1e-5\nthreads = -2"), "run.threads: value -2 is out of range"},
      {"boolean_type", replace(g, "preset = \"glass-soft\"", "preset = \"glass-soft\"\nclamp_normal = 1"),
       "expected true or false"},
      {"syntax_error", replace(g, "dt = 1e-5", "dt = = 1e-5"), "/syntax_error.toml:4"},
      {"output_negative", g + "[output]\nthermo_interval = -1\n", "output.thermo_interval: value -1"},
      {"run_not_table", "run = 3\n", "run: expected a table"},
  };
}

}  // namespace

TEST(RunConfig, GoodFileParses) {
  const RunConfig c = load_run_config(write_config("good.toml", kGood).string());
  EXPECT_EQ(c.scenario_name(), "chute");
  EXPECT_DOUBLE_EQ(c.duration, 0.01);
  EXPECT_DOUBLE_EQ(c.spec<ChuteSpec>().solids_fraction, 0.3);
  EXPECT_EQ(c.spec<ChuteSpec>().fraction, ChuteFraction::dissertation);  // the default
  EXPECT_NE(resolved_toml(c).find("fraction_convention = 'dissertation'"), std::string::npos) << resolved_toml(c);
  const RunConfig slab = load_run_config(
      write_config("free_slab.toml", replace(kGood, "solids_fraction = 0.3",
                                             "solids_fraction = 0.3\nfraction_convention = \"free_slab\""))
          .string());
  EXPECT_EQ(slab.spec<ChuteSpec>().fraction, ChuteFraction::free_slab);
  EXPECT_NE(resolved_toml(c).find("rough_areal_density"), std::string::npos);  // defaults filled in
}

TEST(RunConfig, SplitBottomFilesParseWithDefaults) {
  const RunConfig p = load_run_config(write_config("good_parallel.toml", kGoodParallel).string());
  EXPECT_EQ(p.scenario_name(), "parallel_split_bottom");
  EXPECT_DOUBLE_EQ(p.spec<ParallelSplitBottomSpec>().fill.height, 0.012);
  EXPECT_DOUBLE_EQ(p.spec<ParallelSplitBottomSpec>().speed, 0.01);
  EXPECT_DOUBLE_EQ(p.spec<ParallelSplitBottomSpec>().glued.diameter_min, 0.0015);
  EXPECT_TRUE(p.has_filling());
  const std::string resolved = resolved_toml(p);
  EXPECT_NE(resolved.find("[filling]"), std::string::npos);
  EXPECT_NE(resolved.find("glued_area_fraction"), std::string::npos);
  const RunConfig c = load_run_config(write_config("good_circular.toml", kGoodCircular).string());
  EXPECT_DOUBLE_EQ(c.spec<CircularSplitBottomSpec>().sector_angle, 0.1);
  EXPECT_DOUBLE_EQ(c.spec<CircularSplitBottomSpec>().r_outer, 0.145);
  EXPECT_DOUBLE_EQ(c.settle.kinetic_energy, 1e-10);
  // The resolved file reads back to the same configuration.
  const fs::path again = write_config("resolved_circular.toml", resolved_toml(c));
  const RunConfig c2 = load_run_config(again.string());
  EXPECT_DOUBLE_EQ(c2.spec<CircularSplitBottomSpec>().sector_angle, 0.1);
  EXPECT_DOUBLE_EQ(c2.spec<CircularSplitBottomSpec>().fill.pour_solids_fraction,
                   c.spec<CircularSplitBottomSpec>().fill.pour_solids_fraction);
  EXPECT_EQ(resolved_toml(c2), resolved_toml(c));
}

// The scenario is one of the specs of ScenarioSpec, named by its kName: every name gives a spec
// of its own kind with that name, every scenario's resolved file reads back to the same
// configuration (scenario, table and fill), and only the split-bottom cells have a fill.
TEST(RunConfig, EveryScenarioNameMapsToItsSpecAndResolvesBack) {
  const std::vector<std::string> names = scenario_names();
  ASSERT_EQ(names,
            (std::vector<std::string>{"chute", "parallel_split_bottom", "circular_split_bottom", "experiment_cell"}));
  for (std::size_t k = 0; k < names.size(); ++k) {
    const ScenarioSpec spec = default_scenario(names[k]);
    EXPECT_EQ(spec.index(), k) << names[k];
    EXPECT_EQ(scenario_name(spec), names[k]);
    RunConfig c;
    c.file = "resolved_" + names[k] + ".toml";
    c.scenario = spec;
    EXPECT_EQ(c.has_filling(), names[k] != "chute") << names[k];
    const std::string text = resolved_toml(c);
    EXPECT_NE(text.find("[" + names[k] + "]"), std::string::npos) << text;
    const RunConfig back = load_run_config(write_config(c.file, text).string());
    EXPECT_EQ(back.scenario_name(), names[k]);
    EXPECT_EQ(resolved_toml(back), text) << names[k];
  }
  EXPECT_THROW(default_scenario("hopper"), std::invalid_argument);
}

TEST(RunConfig, BadFilesNameFileLineAndWhatIsAllowed) {
  for (const BadCase& b : bad_cases()) {
    const fs::path p = write_config(std::string(b.name) + ".toml", b.text);
    try {
      load_run_config(p.string());
      ADD_FAILURE() << b.name << ": accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(b.expected), std::string::npos) << b.name << ": " << msg;
      EXPECT_EQ(msg.rfind(p.string(), 0), 0u) << b.name << " does not start with the file name: " << msg;
    }
  }
}

TEST(RunConfig, CommandExitsWithCode2AndCreatesNoRunDirectory) {
  const std::vector<BadCase> cases = bad_cases();
  ASSERT_GE(cases.size(), 20u);
  for (const BadCase& b : cases) {
    const fs::path p = write_config(std::string(b.name) + ".toml", b.text);
    const fs::path out = config_dir() / (std::string("run-") + b.name);
    fs::remove_all(out);
    const std::string cmd =
        std::string(DEMIX_BINARY) + " run " + p.string() + " --out " + out.string() + " --quiet 2>/dev/null";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << b.name;
    EXPECT_EQ(WEXITSTATUS(status), 2) << b.name;
    EXPECT_FALSE(fs::exists(out)) << b.name;
  }
}

// A file that cannot be read is named, with the reason (toml++ alone says "FILE:0:0: File could not
// be opened for reading"); the command exits with code 2 and creates no run directory.
TEST(RunConfig, UnreadableFileIsNamedWithTheReason) {
  const fs::path dir = config_dir();
  fs::create_directories(dir);
  const fs::path missing = dir / "no_such_run.toml";
  fs::remove(missing);
  const std::string expected = "cannot open configuration file '" + missing.string() + "': No such file or directory";
  try {
    load_run_config(missing.string());
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
  try {
    load_run_config(dir.string());
    ADD_FAILURE() << "a directory was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot open configuration file '" + dir.string() + "': it is a directory");
  }
  const fs::path out = dir / "run-no_such_run";
  fs::remove_all(out);
  std::string err;
  EXPECT_EQ(
      run_demix(DEMIX_BINARY, "run " + shell_quote(missing) + " --out " + shell_quote(out) + " --quiet", dir, err), 2);
  EXPECT_NE(err.find(expected), std::string::npos) << err;
  EXPECT_EQ(err.find(":0:0:"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}
