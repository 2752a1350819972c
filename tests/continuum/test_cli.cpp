// The `demix continuum` command end to end, one case or more per subcommand: the options and
// their --config TOML form reach the library (solve, fit: the same numbers either way; strict
// keys), and bad input exits with code 2 naming the file, line, key or option (solve, fit,
// solve2d, fit2d). The numbers themselves are tested through the library (test_commands.cpp,
// test_config.cpp).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_cases.hpp"

using namespace continuum_cases;

namespace {

/// Runs `demix ARGS` in test_dir(); returns the exit code and the two streams.
Result run_demix(const std::string& args) {
  const std::string cmd =
      "cd '" + test_dir().string() + "' && '" + std::string(DEMIX_BIN) + "' " + args + " >stdout.txt 2>stderr.txt";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(test_dir() / "stdout.txt");
  r.err = slurp(test_dir() / "stderr.txt");
  return r;
}

class ContinuumCli : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(test_dir()); }
};

}  // namespace

TEST_F(ContinuumCli, FitFromTomlEqualsTheCommandLine) {
  write_analyze_map("map.csv");
  const Result r = run_demix("continuum fit --map map.csv --species large --q0 2.25e-3 --D0 2e-5 --bootstrap 0");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["converged"].get<bool>());
  // The same fit from a TOML file gives the same numbers.
  write("fit.toml", "map = \"map.csv\"\nspecies = \"large\"\nq0 = 2.25e-3\nD0 = 2e-5\nbootstrap = 0\n");
  const Result c = run_demix("continuum fit --config fit.toml");
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(jc["q"].get<double>(), j["q"].get<double>());
  EXPECT_EQ(jc["D"].get<double>(), j["D"].get<double>());
  EXPECT_EQ(jc["bootstrap_replicates"].get<int>(), 0);  // bootstrap = 0: off
  EXPECT_TRUE(jc["q_err_bootstrap"].is_null());
}

TEST_F(ContinuumCli, AnalyzeMapNeedsTheSpecies) {
  write_analyze_map("map.csv");
  const Result r = run_demix("continuum fit --map map.csv --q0 1e-3 --D0 1e-5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("give --species NAME (species in the map: small, large)"), std::string::npos) << r.err;
  const Result s = run_demix("continuum fit --map map.csv --species medium --q0 1e-3 --D0 1e-5");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("no column 'phi_medium'"), std::string::npos) << s.err;
}

TEST_F(ContinuumCli, SolveFromTomlEqualsTheCommandLine) {
  write("solve.toml",
        "# the options of `continuum solve` as keys\nwidth = 0.06\ncells = 20\nrho = 1500.0\n"
        "sigma_k_exp = [5.0, 60.0]\nq = 4.5e-3\nD = 1e-5\nt_end = 2.0\nt_out = 0.5\nscheme = \"bdf2\"\n"
        "out = \"from_toml.csv\"\n");
  ASSERT_EQ(run_demix("continuum solve --config solve.toml").code, 0);
  ASSERT_EQ(run_demix("continuum solve --width 0.06 --cells 20 --rho 1500 --sigma-k-exp 5 60 --q 4.5e-3 --D 1e-5 "
                      "--t-end 2 --t-out 0.5 --out from_cli.csv")
                .code,
            0);
  EXPECT_EQ(slurp(test_dir() / "from_toml.csv"), slurp(test_dir() / "from_cli.csv"));
  // The command line wins over the file.
  ASSERT_EQ(run_demix("continuum solve --config solve.toml --q 0 --out override.csv").code, 0);
  ASSERT_EQ(run_demix("continuum solve --width 0.06 --cells 20 --rho 1500 --sigma-k-exp 5 60 --q 0 --D 1e-5 "
                      "--t-end 2 --t-out 0.5 --out override_cli.csv")
                .code,
            0);
  EXPECT_EQ(slurp(test_dir() / "override.csv"), slurp(test_dir() / "override_cli.csv"));
}

TEST_F(ContinuumCli, TomlBadKeyOrTypeExitsTwoNamingFileAndLine) {
  write("bad_key.toml", "width = 0.06\ncells = 20\nwidht = 0.05\n");
  Result r = run_demix("continuum solve --config bad_key.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad_key.toml:3: unknown key 'widht'; allowed: width, cells,"), std::string::npos) << r.err;

  write("bad_type.toml", "width = 0.06\ncells = \"twenty\"\n");
  r = run_demix("continuum solve --config bad_type.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad_type.toml:2: cells: expected an integer"), std::string::npos) << r.err;

  write("bad_value.toml",
        "width = -0.06\ncells = 20\nrho = 1500.0\nsigma_k_exp = [5.0, 60.0]\nq = 0.0\n"
        "D = 1e-5\nsteady = true\nout = \"x.csv\"\n");
  r = run_demix("continuum solve --config bad_value.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad_value.toml:1: --width -0.06: must be > 0"), std::string::npos) << r.err;

  write("bad_fit.toml", "map = \"map.csv\"\nq0 = 1e-3\nD0 = [1e-5]\n");
  r = run_demix("continuum fit --config bad_fit.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad_fit.toml:3: D0: expected a number"), std::string::npos) << r.err;

  write("bad_2d.toml", "[grid]\nx = [-0.03, 0.03]\nnx = 8\nz = [0.0, 0.04]\nnz = 4\nnzz = 5\n");
  r = run_demix("continuum solve2d --config bad_2d.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad_2d.toml:6: unknown key 'grid.nzz'; allowed: geometry, x, nx, z, nz"), std::string::npos)
      << r.err;
}

TEST_F(ContinuumCli, Solve2dRunsOnAnAnalyzeProfile) {
  // A DEM-style profile along y (the chute's), uniform in z: the 2-D model equals the 1-D one.
  std::ostringstream prof;
  prof << "bin_center,f_mix,sigma_k_yy\n";
  for (int j = 0; j < 12; ++j) {
    const double y = -0.03 + (j + 0.5) * 0.005;
    prof << demix::format17(y) << ",0.6," << demix::format17(kA * std::exp(kB * std::abs(y))) << '\n';
  }
  write("profile.csv", prof.str());
  write("s2.toml",
        "[grid]\nx = [-0.03, 0.03]\nnx = 12\nz = [0.0, 0.02]\nnz = 2\n[model]\nq = 4.5e-3\nD = 1e-5\n"
        "[fields]\nprofile = \"profile.csv\"\n[time]\nt_end = 2.0\nt_out = 1.0\n"
        "[output]\nfile = \"map2d.csv\"\n");
  const Result r = run_demix("continuum solve2d --config s2.toml");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run_demix("continuum solve --width 0.06 --cells 12 --profile profile.csv --q 4.5e-3 --D 1e-5 "
                      "--t-end 2 --t-out 1 --dt 0.1 --out map1d.csv")
                .code,
            0);
  const demix::CsvTable two = demix::CsvTable::read((test_dir() / "map2d.csv").string());
  const demix::CsvTable one = demix::CsvTable::read((test_dir() / "map1d.csv").string());
  ASSERT_EQ(two.rows(), 2 * one.rows());
  // Rows: frame, then z, then x; the 1-D rows: frame, then y.
  for (std::size_t r2 = 0; r2 < two.rows(); ++r2) {
    const std::size_t frame = r2 / 24, i = r2 % 12;
    EXPECT_NEAR(two.column("phi_l")[r2], one.column("phi_l")[frame * 12 + i], 1e-12);
  }
}

TEST_F(ContinuumCli, Solve2dMobilityBadValueExitsTwo) {
  // An unknown mobility names the file, line, key, value and the allowed values (exit code 2), on
  // the command line the option; a mobility without an analyze grid is refused.
  write("cells.csv", [] {
    std::ostringstream g;
    g << "y_lo,y_hi,y_center,z_lo,z_hi,z_center,f_mix,sigma_k_yy,u_mix,v_mix,w_mix\n";
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 2; ++k) g << grid_row(-0.01, i, k, "0.6,1e-3," + demix::format17(0.01 * i) + ",0,0");
    return g.str();
  }());
  const std::string head = "[grid]\nx = [-0.01, 0.01]\nnx = 4\nz = [0.002, 0.006]\nnz = 2\n[model]\nD = 1e-6\n";
  const std::string tail = "[time]\nt_end = 1.0\n[output]\nfile = \"o.csv\"\n";
  write("bad.toml", head + "[fields]\ngrid = \"cells.csv\"\nmobility = \"sheer\"\n" + tail);
  const Result r = run_demix("continuum solve2d --config bad.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.toml:10: fields.mobility: 'sheer' is not known; allowed: none, shear"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(test_dir() / "o.csv"));
  write("good.toml", head + "[fields]\ngrid = \"cells.csv\"\n" + tail);
  const Result c = run_demix("continuum solve2d --config good.toml --mobility sheer");
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("--mobility 'sheer' is unknown; allowed: none, shear"), std::string::npos) << c.err;
  write("prof.toml", head + "[fields]\nsigma_k_exp = [5.0, 60.0]\nrho = 1500.0\nmobility = \"shear\"\n" + tail);
  const Result p = run_demix("continuum solve2d --config prof.toml");
  EXPECT_EQ(p.code, 2);
  EXPECT_NE(p.err.find("prof.toml:11: fields.mobility: only with grid"), std::string::npos) << p.err;
  const Result f = run_demix("continuum fit2d --map cells.csv --species large --q0 1e-3 --D0 1e-6 --mobility sheer");
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("--mobility 'sheer' is unknown; allowed: none, shear"), std::string::npos) << f.err;
  // [gravity] takes s_g itself or g, incline_deg, c_D, not both.
  write("both.toml", head + "[gravity]\ns_g = 1e-3\nc_D = 2000.0\n[fields]\ngrid = \"cells.csv\"\n" + tail);
  const Result b = run_demix("continuum solve2d --config both.toml");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("both.toml:10: gravity.c_D: give either s_g or g, incline_deg and c_D"), std::string::npos)
      << b.err;
}

// Through the command: `fit2d --fit-gravity` of a map that carries no gravity
// signal — every window as the first (large grains inside r = 115 mm, small outside: a bed that
// segregated before the record) — reported D = 2.7e-25 with null errors and "converged": true.
// Started from the first frame the optimiser drives D towards 0. Now: exit code 0,
// "converged": false, a reason saying D is at its lower bound, null q, D, s_g and errors, the raw
// optimum under "raw", no bootstrap replicates, and one warning line on stderr.
TEST_F(ContinuumCli, Fit2dGravityFitOfAMapWithoutSignalIsNotAResult) {
  const RzCase c;
  std::vector<double> times, pattern;
  for (int w = 0; w < 10; ++w) times.push_back(3.0 * (w + 0.5));
  for (int k = 0; k < c.g.nz; ++k)
    for (int i = 0; i < c.g.nx; ++i) pattern.push_back(i < 4 ? 0.7 : 0.3);
  c.write_map("grid.csv", times, std::vector<std::vector<double>>(times.size(), pattern));
  const Result r = run_demix(
      "continuum fit2d --map grid.csv --species large --q0 1e-3 --D0 4e-6 --s0 1e-4 --fit-gravity "
      "--start-from-first-frame --dt 0.5 --bootstrap 5");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json raw = j.value("raw", nlohmann::json::object());
  std::printf("fit2d of a static map: D = %s, converged %s, reason %s, raw %s\n", j["D"].dump().c_str(),
              j.value("converged", nlohmann::json()).dump().c_str(), j.value("reason", nlohmann::json()).dump().c_str(),
              raw.dump().c_str());
  EXPECT_FALSE(j.value("converged", true));
  EXPECT_NE(j.value("reason", std::string()).find("at its lower bound"), std::string::npos);
  for (const char* name : {"q", "D", "s_g"}) {
    EXPECT_TRUE(j[name].is_null()) << name;
    EXPECT_TRUE(j[std::string(name) + "_std_error"].is_null()) << name;
  }
  EXPECT_LT(raw.value("D", 1.0), 1e-12);
  EXPECT_EQ(j["bootstrap_replicates"].get<int>(), 0);
  EXPECT_NE(r.err.find("demix: warning: continuum fit2d: not a result: "), std::string::npos) << r.err;
}
