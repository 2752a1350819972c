// The `demix continuum` command end to end: the fit of q and D from a space-time map in the format
// of `demix analyze --window` (synthetic: the solver plus noise, with bins without data), and the
// TOML form of `solve`/`fit`/`solve2d` (strict keys: exit code 2, message names file and line).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/continuum/fit.hpp"
#include "demix/continuum/fit2d.hpp"
#include "demix/continuum/projection.hpp"

namespace dc = demix::continuum;
namespace fs = std::filesystem;

namespace {

/// A directory of the running test's own: ctest runs the tests of this file side by side.
fs::path test_dir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return fs::temp_directory_path() / "demix_continuum_cli_test" / info->name();
}

struct Result {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `demix ARGS` in test_dir(); returns the exit code and the two streams.
Result run_demix(const std::string& args) {
  const std::string cmd = "cd '" + test_dir().string() + "' && '" + std::string(DEMIX_BIN) + "' " + args +
                          " >stdout.txt 2>stderr.txt";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(test_dir() / "stdout.txt");
  r.err = slurp(test_dir() / "stderr.txt");
  return r;
}

void write(const std::string& name, const std::string& text) { std::ofstream(test_dir() / name) << text; }

class ContinuumCli : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(test_dir()); }
};

// Truth of the synthetic map: the chute-like profile σ^k_yy = A e^{B|y|}, f_mix = 0.6 (ρ = 2520 f).
constexpr double kWidth = 0.06, kA = 5.0, kB = 60.0, kF = 0.6, kQ = 4.5e-3, kD = 1e-5, kNoise = 0.02;
constexpr int kCells = 30, kWindows = 15;
constexpr double kWindow = 0.4;  // s: window centres 0.2, 0.6, …, 5.8

/// Whether bin j is empty in window k: the two outermost bins in the first two windows, and a
/// few inside.
bool empty_cell(int k, int j) {
  return ((j == 0 || j == kCells - 1) && k < 2) || (k == 6 && j == 11) || (k == 9 && (j == 3 || j == 20));
}

/// Writes an analyze-format map (t, bin_lo, bin_hi, bin_center, f_mix, f_<s>, phi_<s>,
/// sigma_k_yy, sigma_k_yy_<s> for s = small, large): φ^large from the solver plus Gaussian noise;
/// empty cells as analyze writes them (f = 0, φ and σ^k nan). The truth is solved with the profile
/// the map implies: its time means, where an empty window counts 0 (as `fit` averages).
/// Returns the number of empty cells.
int write_analyze_map(const std::string& name) {
  dc::ConcentrationMap grid;
  for (int k = 0; k < kWindows; ++k) grid.times.push_back((k + 0.5) * kWindow);
  const double h = kWidth / kCells;
  std::vector<double> sigma, rho;
  for (int j = 0; j < kCells; ++j) {
    const double y = -0.5 * kWidth + (j + 0.5) * h;
    int full = 0;
    for (int k = 0; k < kWindows; ++k) full += empty_cell(k, j) ? 0 : 1;
    const double share = static_cast<double>(full) / kWindows;
    grid.y.push_back(y);
    sigma.push_back(share * kA * std::exp(kB * std::abs(y)));
    rho.push_back(share * 2520.0 * kF);
  }
  dc::IntegratorOptions opt;
  opt.dt_max = kWindow / 20.0;
  const dc::ConcentrationMap m =
      dc::model_map(grid, dc::StressProfile::table(grid.y, sigma, rho, "truth"), kWidth, 0.5, kQ, kD, opt);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, kNoise);
  std::ostringstream csv;
  csv << "t,bin_lo,bin_hi,bin_center,f_mix,f_small,f_large,phi_small,phi_large,sigma_k_yy,"
         "sigma_k_yy_small,sigma_k_yy_large\n";
  int missing = 0;
  for (int k = 0; k < kWindows; ++k)
    for (int j = 0; j < kCells; ++j) {
      const double y = grid.y[static_cast<std::size_t>(j)];
      const double sk = kA * std::exp(kB * std::abs(y));
      csv << demix::format17(grid.times[static_cast<std::size_t>(k)]) << ',' << demix::format17(y - 0.5 * h)
          << ',' << demix::format17(y + 0.5 * h) << ',' << demix::format17(y) << ',';
      if (empty_cell(k, j)) {
        ++missing;
        csv << "0,0,0,nan,nan,nan,nan,nan\n";
        continue;
      }
      const double phi = std::clamp(m.phi[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] +
                                        normal(rng),
                                    0.0, 1.0);
      csv << demix::format17(kF) << ',' << demix::format17(kF * (1 - phi)) << ',' << demix::format17(kF * phi)
          << ',' << demix::format17(1 - phi) << ',' << demix::format17(phi) << ',' << demix::format17(sk) << ','
          << demix::format17(0.6 * sk) << ',' << demix::format17(0.4 * sk) << '\n';
    }
  write(name, csv.str());
  return missing;
}

}  // namespace

TEST_F(ContinuumCli, FitsAnAnalyzeMapWithEmptyBinsWithinTheReportedErrors) {
  const int missing = write_analyze_map("map.csv");
  // Start a factor 2 away; rho and sigma_k_yy come from the map's own time averages.
  const Result r = run_demix(
      "continuum fit --map map.csv --species large --q0 2.25e-3 --D0 2e-5 --residuals res.csv --bootstrap 40");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::printf("q = %.5e ± %.2e (truth %.2e), D = %.5e ± %.2e (truth %.1e), residual_std %.4f\n",
              j["q"].get<double>(), j["q_std_error"].get<double>(), kQ, j["D"].get<double>(),
              j["D_std_error"].get<double>(), kD, j["residual_std"].get<double>());
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["profile_source"], "map");
  EXPECT_EQ(j["missing_cells"].get<int>(), missing);
  EXPECT_EQ(j["points"].get<int>(), kCells * kWindows - missing);
  EXPECT_NEAR(j["width"].get<double>(), kWidth, 1e-12);  // from the bins: N × spacing
  const double q = j["q"], sq = j["q_std_error"], d = j["D"], sd = j["D_std_error"];
  EXPECT_LT(std::abs(q - kQ), 3.0 * sq);
  EXPECT_LT(std::abs(d - kD), 3.0 * sd);
  EXPECT_LT(sq / kQ, 0.1);
  EXPECT_LT(sd / kD, 0.1);
  EXPECT_NEAR(j["residual_std"].get<double>(), kNoise, 0.15 * kNoise);
  // The bootstrap keys (added; the keys above are unchanged). White noise: the bootstrap spread
  // estimates the same error as s² (JᵀJ)⁻¹, within the sampling error of 40 replicates (≈ 11 %)
  // and the approximations of both (factor 1.6 allowed).
  EXPECT_EQ(j["bootstrap_replicates"].get<int>() + j["bootstrap_failed"].get<int>(), 40);
  EXPECT_EQ(j["bootstrap_scheme"], "cells");
  EXPECT_EQ(j["residual_lag1_autocorrelation"].get<double>(), j["residual_autocorrelation"].get<double>());
  EXPECT_GE(j["block_length"].get<int>(), 1);
  EXPECT_GT(j["q_err_bootstrap"].get<double>(), sq / 1.6);
  EXPECT_LT(j["q_err_bootstrap"].get<double>(), sq * 1.6);
  EXPECT_GT(j["D_err_bootstrap"].get<double>(), sd / 1.6);
  EXPECT_LT(j["D_err_bootstrap"].get<double>(), sd * 1.6);
  // Moving blocks with a given length and seed: the same seed gives the same errors.
  const std::string blocks =
      "continuum fit --map map.csv --species large --q0 4.5e-3 --D0 1e-5 --bootstrap 12 "
      "--bootstrap-scheme blocks --block-length 3 --bootstrap-seed ";
  const Result b1 = run_demix(blocks + "5"), b2 = run_demix(blocks + "5"), b3 = run_demix(blocks + "6");
  ASSERT_EQ(b1.code, 0) << b1.err;
  const nlohmann::json j1 = nlohmann::json::parse(b1.out), j2 = nlohmann::json::parse(b2.out),
                       j3 = nlohmann::json::parse(b3.out);
  EXPECT_EQ(j1["block_length"].get<int>(), 3);
  EXPECT_EQ(j1["block_length_source"], "given");
  EXPECT_EQ(j1["bootstrap_scheme"], "blocks");
  EXPECT_EQ(j1["q_err_bootstrap"].get<double>(), j2["q_err_bootstrap"].get<double>());
  EXPECT_NE(j1["q_err_bootstrap"].get<double>(), j3["q_err_bootstrap"].get<double>());
  // The residual map keeps the empty cells as nan.
  const demix::CsvTable res = demix::CsvTable::read((test_dir() / "res.csv").string());
  int nan_rows = 0;
  for (const double v : res.column("residual")) nan_rows += std::isnan(v) ? 1 : 0;
  EXPECT_EQ(nan_rows, missing);

  // The same fit from a TOML file gives the same numbers; a command-line option overrides it.
  write("fit.toml", "map = \"map.csv\"\nspecies = \"large\"\nq0 = 2.25e-3\nD0 = 2e-5\nbootstrap = 0\n");
  const Result c = run_demix("continuum fit --config fit.toml");
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(jc["q"].get<double>(), q);
  EXPECT_EQ(jc["D"].get<double>(), d);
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

  write("bad_value.toml", "width = -0.06\ncells = 20\nrho = 1500.0\nsigma_k_exp = [5.0, 60.0]\nq = 0.0\n"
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
  write("s2.toml", "[grid]\nx = [-0.03, 0.03]\nnx = 12\nz = [0.0, 0.02]\nnz = 2\n[model]\nq = 4.5e-3\nD = 1e-5\n"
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

TEST_F(ContinuumCli, Solve2dRunsOnAnAnalyzeGrid) {
  // The cells of `analyze --grid y,z` (y outer, z inner), fields uniform in z and no mean flow: the
  // 2-D model equals the 1-D one on the same profile. A cell without particles is refused.
  std::ostringstream grid, prof;
  grid << "y_lo,y_hi,y_center,z_lo,z_hi,z_center,f_mix,sigma_k_yy,v_mix,w_mix\n";
  prof << "bin_center,f_mix,sigma_k_yy\n";
  for (int i = 0; i < 12; ++i) {
    const double y = -0.03 + (i + 0.5) * 0.005, sk = kA * std::exp(kB * std::abs(y));
    prof << demix::format17(y) << ",0.6," << demix::format17(sk) << '\n';
    for (int k = 0; k < 3; ++k)
      grid << demix::format17(y - 0.0025) << ',' << demix::format17(y + 0.0025) << ',' << demix::format17(y) << ','
           << demix::format17(0.004 * k) << ',' << demix::format17(0.004 * (k + 1)) << ',' << demix::format17(0.004 * k + 0.002)
           << ",0.6," << demix::format17(sk) << ",0,0\n";
  }
  write("cells.csv", grid.str());
  write("profile12.csv", prof.str());
  write("s2g.toml", "[grid]\nx = [-0.03, 0.03]\nnx = 12\nz = [0.0, 0.012]\nnz = 3\n[model]\nq = 4.5e-3\nD = 1e-5\n"
                    "[fields]\ngrid = \"cells.csv\"\n[time]\nt_end = 2.0\nt_out = 1.0\n[output]\nfile = \"grid2d.csv\"\n");
  const Result r = run_demix("continuum solve2d --config s2g.toml");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run_demix("continuum solve --width 0.06 --cells 12 --profile profile12.csv --q 4.5e-3 --D 1e-5 "
                      "--t-end 2 --t-out 1 --dt 0.1 --out grid1d.csv")
                .code,
            0);
  const demix::CsvTable two = demix::CsvTable::read((test_dir() / "grid2d.csv").string());
  const demix::CsvTable one = demix::CsvTable::read((test_dir() / "grid1d.csv").string());
  ASSERT_EQ(two.rows(), 3 * one.rows());
  for (std::size_t r2 = 0; r2 < two.rows(); ++r2)
    EXPECT_NEAR(two.column("phi_l")[r2], one.column("phi_l")[(r2 / 36) * 12 + r2 % 12], 1e-12);
  // An empty cell (above a free surface) stops with its line.
  std::string text = grid.str();
  const std::size_t at = text.find(",0.6,", text.find('\n', text.find('\n') + 1));
  text.replace(at, 5, ",0,");
  write("cells_empty.csv", text);
  write("s2e.toml", "[grid]\nx = [-0.03, 0.03]\nnx = 12\nz = [0.0, 0.012]\nnz = 3\n[model]\nD = 1e-5\n"
                    "[fields]\ngrid = \"cells_empty.csv\"\n[time]\nt_end = 1.0\n[output]\nfile = \"e.csv\"\n");
  const Result e = run_demix("continuum solve2d --config s2e.toml");
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("cells_empty.csv:3: density 0 kg/m^3 is not > 0"), std::string::npos) << e.err;
}

// The cells of an `analyze --grid` file: 10 × 4 cells of 5 mm from x0 and dz from z0, f_mix 0.6,
// σ^k(x) and a noisy, compacting mean flow (u_x ~ 1e-3 N(0, 1), w ~ −1e-3 + 1e-3 N(0, 1) m/s,
// drawn in that order per cell); `between` is written between the two velocity columns.
std::string noisy_compacting_grid(const std::string& header, double x0, double z0, double dz,
                                  const std::function<double(double)>& sigma, const std::string& between,
                                  std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  std::ostringstream grid;
  grid << header << '\n';
  for (int i = 0; i < 10; ++i) {
    const double x = x0 + (i + 0.5) * 0.005;
    for (int k = 0; k < 4; ++k)
      grid << demix::format17(x - 0.0025) << ',' << demix::format17(x + 0.0025) << ',' << demix::format17(x) << ','
           << demix::format17(z0 + dz * k) << ',' << demix::format17(z0 + dz * (k + 1)) << ','
           << demix::format17(z0 + dz * (k + 0.5)) << ",0.6," << demix::format17(sigma(x)) << ','
           << demix::format17(1e-3 * noise(rng)) << between << ',' << demix::format17(-1e-3 + 1e-3 * noise(rng)) << '\n';
  }
  return grid.str();
}

/// The report of a solve2d run on one of the noisy, compacting grids: the flow was projected (a
/// divergence above 0.1 before, below 1e-12 after, 30–100 % of it removed), ∫φ kept to 1e-12 and
/// φ in [0, 1].
void expect_projected_conservative_and_bounded(const nlohmann::json& report) {
  EXPECT_EQ(report["flow"], "projected");
  const double removed = report["projection"]["removed_fraction"].get<double>();
  EXPECT_GT(removed, 0.3);
  EXPECT_LT(removed, 1.0);
  EXPECT_GT(report["projection"]["divergence_before"].get<double>(), 0.1);
  EXPECT_LT(report["projection"]["divergence_after"].get<double>(), 1e-12);
  EXPECT_LT(std::abs(report["relative_mass_change"].get<double>()), 1e-12);
  EXPECT_GE(report["phi_min"].get<double>(), 0.0);
  EXPECT_LE(report["phi_max"].get<double>(), 1.0);
}

TEST_F(ContinuumCli, Solve2dTakesThePolarFlowOfAnRzGrid) {
  // An analyze --grid r,z file of the circular cell's annulus carries the polar mean flow (u_r,
  // w_mix), here noisy and compacting: solve2d projects it in the axisymmetric metric (discrete
  // divergence ≈ 0, no wall flux), conserves ∫φ r dr dz and keeps φ in [0, 1]; flow = false
  // drops it.
  std::mt19937 rng(7);
  auto sigma = [](double r) { return 0.01 + 0.5 * std::exp(-(r - 0.12) * (r - 0.12) / 1e-4); };
  const std::string grid = noisy_compacting_grid("r_lo,r_hi,r_center,z_lo,z_hi,z_center,f_mix,sigma_k_zz,u_r,u_theta,w_mix",
                                                 0.095, 0.002, 0.003, sigma, ",0.05", rng);
  write("rz.csv", grid);
  const std::string base =
      "[grid]\ngeometry = \"axisymmetric\"\nx = [0.095, 0.145]\nnx = 10\nz = [0.002, 0.014]\nnz = 4\n"
      "[model]\nq = 0.002\nD = 1e-6\n[fields]\ngrid = \"rz.csv\"\nsigma = \"sigma_k_zz\"\n";
  write("rzp.toml", base + "[time]\nt_end = 5.0\nt_out = 1.0\n[output]\nfile = \"rzp.csv\"\nreport = \"rzp.json\"\n");
  write("rzn.toml", base + "flow = false\n[time]\nt_end = 5.0\nt_out = 1.0\n[output]\nfile = \"rzn.csv\"\n"
                           "report = \"rzn.json\"\n");
  const Result p = run_demix("continuum solve2d --config rzp.toml");
  ASSERT_EQ(p.code, 0) << p.err;
  const nlohmann::json jp = nlohmann::json::parse(slurp(test_dir() / "rzp.json"));
  expect_projected_conservative_and_bounded(jp);
  const Result n = run_demix("continuum solve2d --config rzn.toml");
  ASSERT_EQ(n.code, 0) << n.err;
  const nlohmann::json jn = nlohmann::json::parse(slurp(test_dir() / "rzn.json"));
  EXPECT_NE(jn["flow"], "projected");
  EXPECT_FALSE(jn.contains("projection"));
  // The flow moves material: the two solutions differ.
  const demix::CsvTable a = demix::CsvTable::read((test_dir() / "rzp.csv").string());
  const demix::CsvTable b = demix::CsvTable::read((test_dir() / "rzn.csv").string());
  ASSERT_EQ(a.rows(), b.rows());
  double diff = 0.0;
  for (std::size_t r = 0; r < a.rows(); ++r) diff = std::max(diff, std::abs(a.column("phi_l")[r] - b.column("phi_l")[r]));
  EXPECT_GT(diff, 1e-6);
}

TEST_F(ContinuumCli, Solve2dProjectsANoisyAnalyzeGridFlow) {
  // An analyze --grid y,z file with a noisy, compacting mean flow (w < 0, not divergence-free):
  // by default solve2d projects it onto a divergence-free field with no wall flux, reports the
  // removed fraction on stderr and in the report, conserves ∫φ and keeps φ in [0, 1];
  // project_flow = false keeps the raw flow (which spreads φ more).
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto sigma = [](double y) { return 0.001 + 0.02 * std::exp(-y * y / 1e-4); };
  const std::string grid = noisy_compacting_grid("y_lo,y_hi,y_center,z_lo,z_hi,z_center,f_mix,sigma_k_yy,v_mix,w_mix",
                                                 -0.025, 0.002, 0.002, sigma, "", rng);
  write("noisy.csv", grid);
  const std::string base =
      "[grid]\nx = [-0.025, 0.025]\nnx = 10\nz = [0.002, 0.010]\nnz = 4\n[model]\nq = 0.0039\nD = 1e-5\n"
      "[fields]\ngrid = \"noisy.csv\"\n";
  write("np.toml", base + "[time]\nt_end = 5.0\nt_out = 1.0\n[output]\nfile = \"np.csv\"\nreport = \"np.json\"\n");
  write("nr.toml", base + "project_flow = false\n[time]\nt_end = 5.0\nt_out = 1.0\n[output]\nfile = \"nr.csv\"\n"
                          "report = \"nr.json\"\n");
  const Result p = run_demix("continuum solve2d --config np.toml");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_NE(p.err.find("solve2d: flow projection removed"), std::string::npos) << p.err;
  const nlohmann::json jp = nlohmann::json::parse(slurp(test_dir() / "np.json"));
  expect_projected_conservative_and_bounded(jp);
  const Result r = run_demix("continuum solve2d --config nr.toml");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("flow projection"), std::string::npos) << r.err;
  const nlohmann::json jr = nlohmann::json::parse(slurp(test_dir() / "nr.json"));
  EXPECT_EQ(jr["flow"], "cells");
  EXPECT_FALSE(jr.contains("projection"));
  EXPECT_GT(jr["phi_max"].get<double>() - jr["phi_min"].get<double>(),
            jp["phi_max"].get<double>() - jp["phi_min"].get<double>());
  // A fields file with a flow is projected only on request.
  std::ostringstream fields;
  fields << "x,z,sigma_k,rho,u_x,u_z\n";
  for (int i = 0; i < 10; ++i)
    for (int k = 0; k < 4; ++k)
      fields << demix::format17(-0.0225 + 0.005 * i) << ',' << demix::format17(0.003 + 0.002 * k) << ",0.01,1500,"
             << demix::format17(1e-3 * noise(rng)) << ',' << demix::format17(-1e-3 + 1e-3 * noise(rng)) << '\n';
  write("nf.csv", fields.str());
  const std::string fbase =
      "[grid]\nx = [-0.025, 0.025]\nnx = 10\nz = [0.002, 0.010]\nnz = 4\n[model]\nD = 1e-5\n[fields]\n"
      "file = \"nf.csv\"\n";
  const std::string ftail = "[time]\nt_end = 1.0\n[output]\nfile = \"nf_out.csv\"\nreport = \"nf.json\"\n";
  write("nf0.toml", fbase + ftail);
  write("nf1.toml", fbase + "project_flow = true\n" + ftail);
  ASSERT_EQ(run_demix("continuum solve2d --config nf0.toml").code, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(test_dir() / "nf.json"))["flow"], "cells");
  ASSERT_EQ(run_demix("continuum solve2d --config nf1.toml").code, 0);
  const nlohmann::json jf = nlohmann::json::parse(slurp(test_dir() / "nf.json"));
  EXPECT_EQ(jf["flow"], "projected");
  EXPECT_LT(jf["projection"]["divergence_after"].get<double>(), 1e-12);
  // Uniform φ0, no segregation: a divergence-free flow keeps φ uniform.
  EXPECT_NEAR(jf["phi_min"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(jf["phi_max"].get<double>(), 0.5, 1e-12);
  // project_flow without a cell field is refused.
  write("nb.toml", "[grid]\nx = [-0.03, 0.03]\nnx = 8\nz = [0.0, 0.04]\nnz = 4\n[model]\nD = 1e-5\n"
                   "[fields]\nsigma_k_exp = [5.0, 60.0]\nrho = 1500.0\nproject_flow = true\n[time]\nt_end = 1.0\n"
                   "[output]\nfile = \"nb.csv\"\n");
  const Result b = run_demix("continuum solve2d --config nb.toml");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("project_flow: only with grid"), std::string::npos) << b.err;
}

namespace {

/// The r-z cells of an analyze `--grid r,z --window 3` map of the split-bottom annulus (8 x 4 cells,
/// r 95-145 mm, z 2-14 mm): f_mix = 0.6, sigma_k_yy peaked at a band leaning inward with height.
struct RzCase {
  dc::Grid2D g;
  dc::Fields2D f;
  double dx = 0, dz = 0;
  RzCase() {
    g.geometry = dc::Geometry::axisymmetric;
    g.x_min = 0.095;
    g.x_max = 0.145;
    g.nx = 8;
    g.z_min = 0.002;
    g.z_max = 0.014;
    g.nz = 4;
    dx = (g.x_max - g.x_min) / g.nx;
    dz = (g.z_max - g.z_min) / g.nz;
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        const double r = g.x_min + (i + 0.5) * dx, z = g.z_min + (k + 0.5) * dz;
        f.sigma_k.push_back(0.2 + 2.0 * std::exp(-std::pow((r - 0.121 + 0.8 * (z - g.z_min)) / 0.008, 2)) *
                                      (1.0 + 30.0 * (z - g.z_min)));
        f.rho.push_back(2520.0 * 0.6);
      }
  }
  /// Writes `name` with phi_large = phi[window][cell] at the windows `times`, no mean flow.
  void write_map(const std::string& name, const std::vector<double>& times,
                 const std::vector<std::vector<double>>& phi) const {
    std::ostringstream csv;
    csv << "t,r_lo,r_hi,r_center,z_lo,z_hi,z_center,f_mix,phi_large,phi_small,sigma_k_yy,u_r,w_mix\n";
    for (std::size_t w = 0; w < times.size(); ++w)
      for (int i = 0; i < g.nx; ++i)
        for (int k = 0; k < g.nz; ++k) {  // analyze's order: r outer, z inner
          const auto c = static_cast<std::size_t>(k * g.nx + i);
          const double r = g.x_min + (i + 0.5) * dx, z = g.z_min + (k + 0.5) * dz;
          csv << demix::format17(times[w]) << ',' << demix::format17(r - 0.5 * dx) << ',' << demix::format17(r + 0.5 * dx)
              << ',' << demix::format17(r) << ',' << demix::format17(z - 0.5 * dz) << ',' << demix::format17(z + 0.5 * dz)
              << ',' << demix::format17(z) << ",0.6," << demix::format17(phi[w][c]) << ',' << demix::format17(1 - phi[w][c])
              << ',' << demix::format17(f.sigma_k[c]) << ",0,0\n";
        }
    write(name, csv.str());
  }
};

/// Writes `name`: the map of RzCase over 10 windows of 3 s with phi_large from the 2-D solver with
/// `truth` plus white noise of standard deviation `noise`.
void write_rz_grid_map(const std::string& name, const dc::Model2DParams& truth, double noise, std::uint64_t seed) {
  const RzCase c;
  dc::Map2D times;
  for (int w = 0; w < 10; ++w) times.times.push_back(3.0 * (w + 0.5));
  dc::IntegratorOptions opt;
  opt.dt_max = 0.5;
  dc::Map2D m = dc::model_map2d(times, c.g, c.f, truth, std::vector<double>(32, 0.5), 0.0, opt);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, noise);
  for (auto& row : m.phi)
    for (double& v : row) v += normal(rng);
  c.write_map(name, times.times, m.phi);
}

}  // namespace

TEST_F(ContinuumCli, Fit2dRecoversTheParametersOfAnAnalyzeGridMap) {
  // The r-z map of write_rz_grid_map with q = 2e-3 s, D = 2e-6 m^2/s, s_g = 2e-4 m/s, noise 0.03.
  dc::Model2DParams truth;
  truth.q = 2e-3;
  truth.diffusivity = 2e-6;
  truth.gravity_speed = 2e-4;
  write_rz_grid_map("grid.csv", truth, 0.03, 11);
  const Result r = run_demix(
      "continuum fit2d --map grid.csv --species large --q0 1e-3 --D0 4e-6 --s0 1e-4 --fit-gravity --phi0 0.5 "
      "--dt 0.5 --bootstrap 10 --residuals res2d.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double want[3] = {truth.q, truth.diffusivity, truth.gravity_speed};
  int n = 0;
  for (const char* name : {"q", "D", "s_g"}) {
    const double v = j[name], se = j[std::string(name) + "_std_error"];
    std::printf("fit2d: %s = %.4e +- %.2e (bootstrap %.2e), truth %.3e\n", name, v, se,
                j[std::string(name) + "_err_bootstrap"].get<double>(), want[n]);
    EXPECT_LT(std::abs(v - want[n]), 3.0 * se) << name;
    EXPECT_LT(se, 0.2 * want[n]) << name;
    ++n;
  }
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j.value("reason", std::string("(no reason key)")), "");
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_EQ(j["grid"]["geometry"], "axisymmetric");
  EXPECT_EQ(j["grid"]["nx"].get<int>(), 8);
  EXPECT_EQ(j["grid"]["nz"].get<int>(), 4);
  EXPECT_EQ(j["points"].get<int>(), 320);
  EXPECT_EQ(j["flow"], "projected");
  EXPECT_NEAR(j["residual_std"].get<double>(), 0.03, 0.15 * 0.03);
  EXPECT_GT(j["baseline_rms"].get<double>(), 2.0 * j["residual_rms"].get<double>());
  EXPECT_NEAR(j["correlation"][0][0].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j["bootstrap_replicates"].get<int>() + j["bootstrap_failed"].get<int>(), 10);
  const demix::CsvTable res = demix::CsvTable::read((test_dir() / "res2d.csv").string());
  EXPECT_EQ(res.rows(), 320U);
  // A y-z map is read as planar; a map without phi of the species is refused.
  const Result bad = run_demix("continuum fit2d --map grid.csv --species medium --q0 1e-3 --D0 4e-6");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("no column 'phi_medium'"), std::string::npos) << bad.err;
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

namespace {

/// The streamwise velocity of the sheared y-z grids below: rigid at -V for cells i <= lo, at +V
/// for i >= hi, linear in between (the parallel split-bottom cell's halves and its shear band).
double band_velocity(int i, int lo, int hi, double v) {
  return v * std::clamp(2.0 * (i - lo) / (hi - lo) - 1.0, -1.0, 1.0);
}

/// One row of an analyze --grid y,z file (y outer, z inner; 5 mm x 2 mm cells from (y0, 2 mm)):
/// the bin edges and centres, then `rest`.
std::string grid_row(double y0, int i, int k, const std::string& rest) {
  const double y = y0 + (i + 0.5) * 0.005, z = 0.002 + (k + 0.5) * 0.002;
  return demix::format17(y - 0.0025) + ',' + demix::format17(y + 0.0025) + ',' + demix::format17(y) + ',' +
         demix::format17(z - 0.001) + ',' + demix::format17(z + 0.001) + ',' + demix::format17(z) + ',' + rest + '\n';
}

}  // namespace

TEST_F(ContinuumCli, Solve2dShearMobilityFreezesTheRigidPart) {
  // An analyze --grid y,z file (12 x 4 cells) whose streamwise velocity u_mix rises linearly from 0
  // over cells 0-6 and is rigid (V) from cell 6 on, no mean flow in y-z, sigma^k only in the band:
  // with mobility = "shear" (w = gamma_dot/gamma_dot_max, D w and s_g w) every face beyond cell 7
  // has w = 0 and no sigma^k gradient, so cells 8-11 keep phi0 to round-off while the band
  // segregates under gravity; without the mobility gravity layers the rigid part too. Mass is
  // conserved to 1e-12 either way.
  constexpr double kV = 0.06, kDx = 0.005;
  std::ostringstream grid;
  grid << "y_lo,y_hi,y_center,z_lo,z_hi,z_center,f_mix,sigma_k_yy,u_mix,v_mix,w_mix\n";
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 4; ++k) {
      const double u = kV * std::min(i, 6) / 6.0;
      const double sk = 1e-4 + 0.02 * (1.0 - std::min(i, 7) / 7.0) * (1.0 + 0.5 * (3 - k) / 3.0);
      grid << grid_row(-0.03, i, k, "0.6," + demix::format17(sk) + ',' + demix::format17(u) + ",0,0");
    }
  write("shear.csv", grid.str());
  auto config = [](const std::string& mobility, const std::string& name) {
    return "[grid]\nx = [-0.03, 0.03]\nnx = 12\nz = [0.002, 0.010]\nnz = 4\n[model]\nq = 2e-3\nD = 1e-6\n"
           "[gravity]\ns_g = 1e-3\n[fields]\ngrid = \"shear.csv\"\nflow = false\n" +
           mobility + "[time]\nt_end = 20.0\nt_out = 2.0\n[output]\nfile = \"" + name + ".csv\"\nreport = \"" +
           name + ".json\"\n";
  };
  write("mob.toml", config("mobility = \"shear\"\n", "mob"));
  write("none.toml", config("", "none"));
  write("cli.toml", config("", "cli"));
  for (const char* run : {"continuum solve2d --config mob.toml", "continuum solve2d --config none.toml",
                          "continuum solve2d --config cli.toml --mobility shear"}) {
    const Result r = run_demix(run);
    ASSERT_EQ(r.code, 0) << run << ": " << r.err;
  }
  const nlohmann::json jm = nlohmann::json::parse(slurp(test_dir() / "mob.json"));
  EXPECT_EQ(jm["mobility"], "shear");
  // gamma_dot_max = V / (6 dx): the central differences in cells 1-5 and the one-sided one in cell 0.
  EXPECT_NEAR(jm["shear_rate_max"].get<double>(), kV / (6.0 * kDx), 1e-12 * kV / kDx);
  EXPECT_LT(std::abs(jm["relative_mass_change"].get<double>()), 1e-12);
  const nlohmann::json jn = nlohmann::json::parse(slurp(test_dir() / "none.json"));
  EXPECT_EQ(jn["mobility"], "none");
  EXPECT_LT(std::abs(jn["relative_mass_change"].get<double>()), 1e-12);
  const demix::CsvTable mob = demix::CsvTable::read((test_dir() / "mob.csv").string());
  const demix::CsvTable none = demix::CsvTable::read((test_dir() / "none.csv").string());
  const demix::CsvTable cli = demix::CsvTable::read((test_dir() / "cli.csv").string());
  ASSERT_EQ(mob.rows(), 11U * 48U);
  ASSERT_EQ(none.rows(), mob.rows());
  ASSERT_EQ(cli.rows(), mob.rows());
  double frozen = 0, frozen_none = 0, band_top = 0, cli_diff = 0;
  const std::vector<double>& x = mob.column("x");
  const std::vector<double>& z = mob.column("z");
  for (std::size_t r = 0; r < mob.rows(); ++r) {
    const double phi = mob.column("phi_l")[r];
    const auto i = std::lround((x[r] + 0.03) / kDx - 0.5);
    if (i >= 8) {
      frozen = std::max(frozen, std::abs(phi - 0.5));
      frozen_none = std::max(frozen_none, std::abs(none.column("phi_l")[r] - 0.5));
    }
    if (i <= 5 && z[r] > 0.008) band_top = std::max(band_top, phi - 0.5);
    cli_diff = std::max(cli_diff, std::abs(phi - cli.column("phi_l")[r]));
  }
  std::printf("shear mobility: rigid cells |phi - phi0| <= %.3g (%.3g without it), band top +%.3g\n", frozen,
              frozen_none, band_top);
  EXPECT_LE(frozen, 1e-14);
  EXPECT_GT(frozen_none, 0.05);
  EXPECT_GT(band_top, 0.05);
  EXPECT_EQ(cli_diff, 0.0);  // --mobility shear is the key's value
  // A grid whose streamwise velocity does not shear has no shear mobility.
  write("rigid.csv", [&] {
    std::ostringstream g;
    g << "y_lo,y_hi,y_center,z_lo,z_hi,z_center,f_mix,sigma_k_yy,u_mix,v_mix,w_mix\n";
    for (int i = 0; i < 12; ++i)
      for (int k = 0; k < 4; ++k) g << grid_row(-0.03, i, k, "0.6,1e-4,0.06,0,0");
    return g.str();
  }());
  std::string text = config("mobility = \"shear\"\n", "rigid");
  text.replace(text.find("shear.csv"), 9, "rigid.csv");
  write("rigid.toml", text);
  const Result e = run_demix("continuum solve2d --config rigid.toml");
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("does not shear"), std::string::npos) << e.err;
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
  EXPECT_NE(r.err.find("bad.toml:10: fields.mobility: 'sheer' is not known; allowed: none, shear"),
            std::string::npos)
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
  const Result f =
      run_demix("continuum fit2d --map cells.csv --species large --q0 1e-3 --D0 1e-6 --mobility sheer");
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("--mobility 'sheer' is unknown; allowed: none, shear"), std::string::npos) << f.err;
  // [gravity] takes s_g itself or g, incline_deg, c_D, not both.
  write("both.toml", head + "[gravity]\ns_g = 1e-3\nc_D = 2000.0\n[fields]\ngrid = \"cells.csv\"\n" + tail);
  const Result b = run_demix("continuum solve2d --config both.toml");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("both.toml:10: gravity.c_D: give either s_g or g, incline_deg and c_D"), std::string::npos)
      << b.err;
}

TEST_F(ContinuumCli, Solve2dWithTheFittedShearMobilityReproducesFit2d) {
  // fit2d --mobility shear on a windowed y-z map (10 x 4 cells, 8 windows of 2 s; rigid halves at
  // -/+V beside a band, a noisy compacting v, w; phi from the model with w = gamma_dot/gamma_dot_max
  // plus noise), then solve2d on the same map with the fitted q, D, s_g and mobility = "shear":
  // the same time-averaged fields, projected flow and mobility, so the same model map (the fit's
  // residual file) and the same RMS against the data. Without the mobility the RMS is larger.
  constexpr int kNx = 10, kNz = 4, kW = 8;
  constexpr double kV = 0.06, kT = 2.0;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::vector<std::string>> rest(kW, std::vector<std::string>(kNx * kNz));
  for (int w = 0; w < kW; ++w)
    for (int i = 0; i < kNx; ++i)
      for (int k = 0; k < kNz; ++k) {
        const double u = band_velocity(i, 2, 7, kV) + 1e-3 * normal(rng);
        const double band = 1.0 - std::abs(band_velocity(i, 2, 7, 1.0));  // 1 at the centre, 0 outside
        const double sk = 1e-3 + 0.5 * band * (1.0 + 0.5 * (3 - k) / 3.0);
        rest[w][static_cast<std::size_t>(k * kNx + i)] =
            demix::format17(0.6 + 0.01 * normal(rng)) + ',' + demix::format17(sk * (1.0 + 0.1 * normal(rng))) + ',' +
            demix::format17(u) + ',' + demix::format17(1e-4 * normal(rng)) + ',' +
            demix::format17(-1e-4 + 1e-4 * normal(rng));
      }
  auto write_map = [&](const std::string& name, const dc::Map2D* phi) {
    std::ostringstream csv;
    csv << "t,y_lo,y_hi,y_center,z_lo,z_hi,z_center,f_mix,sigma_k_yy,u_mix,v_mix,w_mix,phi_large\n";
    for (int w = 0; w < kW; ++w)
      for (int i = 0; i < kNx; ++i)
        for (int k = 0; k < kNz; ++k) {
          const auto c = static_cast<std::size_t>(k * kNx + i);
          const double p = phi == nullptr ? 0.5 : phi->phi[static_cast<std::size_t>(w)][c];
          csv << demix::format17(kT * (w + 1)) << ','
              << grid_row(-0.025, i, k, rest[static_cast<std::size_t>(w)][c] + ',' + demix::format17(p));
        }
    write(name, csv.str());
  };
  // The truth: the model on the map's own time-averaged fields, projected flow and shear mobility.
  write_map("fields.csv", nullptr);
  const std::string fields_path = (test_dir() / "fields.csv").string();
  const dc::GridMapLayout layout = dc::grid_map_layout(fields_path);
  dc::Fields2D fields =
      dc::fields_from_grid_map(fields_path, layout, 2520.0, dc::FieldColumns::analyze("y", "sigma_k_yy"));
  dc::project_fields_flow(layout.grid, fields);
  fields.mobility = dc::shear_mobility_from_grid_map(fields_path, layout).w;
  dc::Model2DParams truth;
  truth.q = 2e-3;
  truth.diffusivity = 1.5e-6;
  truth.gravity_speed = 1e-3;
  dc::Map2D times;
  for (int w = 0; w < kW; ++w) times.times.push_back(kT * (w + 1));
  dc::IntegratorOptions opt;
  opt.dt_max = 0.2;
  dc::Map2D data = dc::model_map2d(times, layout.grid, fields, truth, std::vector<double>(kNx * kNz, 0.5), 0.0, opt);
  for (auto& row : data.phi)
    for (double& v : row) v = std::clamp(v + 0.02 * normal(rng), 0.0, 1.0);
  write_map("map.csv", &data);
  const Result fit = run_demix(
      "continuum fit2d --map map.csv --species large --q0 1e-3 --D0 3e-6 --s0 5e-4 --fit-gravity --mobility shear "
      "--phi0 0.5 --dt 0.2 --bootstrap 0 --residuals res.csv");
  ASSERT_EQ(fit.code, 0) << fit.err;
  const nlohmann::json j = nlohmann::json::parse(fit.out);
  ASSERT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["mobility"], "shear");
  for (const char* name : {"q", "D", "s_g"})
    std::printf("fit2d --mobility shear: %s = %.4e +- %.2e\n", name, j[name].get<double>(),
                j[std::string(name) + "_std_error"].get<double>());
  EXPECT_LT(std::abs(j["s_g"].get<double>() - truth.gravity_speed), 3.0 * j["s_g_std_error"].get<double>());
  auto solve = [&](const std::string& name, const std::string& mobility) {
    write(name + ".toml", "[grid]\nx = [-0.025, 0.025]\nnx = 10\nz = [0.002, 0.010]\nnz = 4\n[model]\nq = " +
                              demix::format17(j["q"].get<double>()) + "\nD = " + demix::format17(j["D"].get<double>()) +
                              "\nphi0 = 0.5\n[gravity]\ns_g = " + demix::format17(j["s_g"].get<double>()) +
                              "\n[fields]\ngrid = \"map.csv\"\n" + mobility +
                              "[time]\nt_end = 16.0\nt_out = 2.0\ndt = 0.2\n[output]\nfile = \"" + name +
                              ".csv\"\nreport = \"" + name + ".json\"\n");
    const Result r = run_demix("continuum solve2d --config " + name + ".toml");
    EXPECT_EQ(r.code, 0) << r.err;
    return demix::CsvTable::read((test_dir() / (name + ".csv")).string());
  };
  const demix::CsvTable fwd = solve("fwd", "mobility = \"shear\"\n");
  const demix::CsvTable res = demix::CsvTable::read((test_dir() / "res.csv").string());
  ASSERT_EQ(fwd.rows(), static_cast<std::size_t>((kW + 1) * kNx * kNz));  // t = 0 and the 8 windows
  ASSERT_EQ(res.rows(), static_cast<std::size_t>(kW * kNx * kNz));
  const std::size_t cells = kNx * kNz;
  auto rms_against_data = [&](const demix::CsvTable& model, double& max_model_diff) {
    double rss = 0;
    max_model_diff = 0;
    for (std::size_t r = 0; r < res.rows(); ++r) {
      const std::size_t m = r + cells;  // the model's rows skip the frame at t = 0
      EXPECT_DOUBLE_EQ(model.column("t")[m], res.column("t")[r]);
      EXPECT_NEAR(model.column("x")[m], res.column("x")[r], 1e-15);
      EXPECT_NEAR(model.column("z")[m], res.column("z")[r], 1e-15);
      max_model_diff = std::max(max_model_diff, std::abs(model.column("phi_l")[m] - res.column("phi_l_model")[r]));
      const double e = model.column("phi_l")[m] - res.column("phi_l_data")[r];
      rss += e * e;
    }
    return std::sqrt(rss / static_cast<double>(res.rows()));
  };
  double diff = 0;
  const double rms = rms_against_data(fwd, diff);
  std::printf("solve2d forward: max |phi - fit2d model| = %.3g, RMS %.6g (fit2d %.6g)\n", diff, rms,
              j["residual_rms"].get<double>());
  EXPECT_LT(diff, 1e-12);
  EXPECT_NEAR(rms, j["residual_rms"].get<double>(), 1e-12);
  const nlohmann::json rep = nlohmann::json::parse(slurp(test_dir() / "fwd.json"));
  EXPECT_EQ(rep["mobility"], "shear");
  EXPECT_EQ(rep["flow"], "projected");
  EXPECT_NEAR(rep["shear_rate_max"].get<double>(), j["shear_rate_max"].get<double>(),
              1e-14 * j["shear_rate_max"].get<double>());
  EXPECT_NEAR(rep["projection"]["removed_fraction"].get<double>(), j["projection"]["removed_fraction"].get<double>(),
              1e-14);
  EXPECT_LT(std::abs(rep["relative_mass_change"].get<double>()), 1e-12);
  // The mobility matters: the same q, D, s_g without it fit the map worse.
  double diff_none = 0;
  const double rms_none = rms_against_data(solve("plain", ""), diff_none);
  std::printf("solve2d without the mobility: RMS %.6g\n", rms_none);
  EXPECT_GT(diff_none, 0.05);
  EXPECT_GT(rms_none, 1.5 * rms);
}
