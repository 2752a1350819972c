// `demix continuum fit`, `solve2d` and `fit2d` through their library calls (commands_1d.hpp,
// commands_2d.hpp), in-process: the fit of q and D from a space-time map in the format of `demix
// analyze --window` (synthetic: the solver plus noise, with bins without data), the 2-D model on
// analyze profiles and grids (the 1-D model's numbers, the projected polar and planar mean flows,
// the shear mobility) and the 2-D fit. test_cli.cpp runs the binary for the wiring.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_cases.hpp"
#include "demix/continuum/commands_1d.hpp"
#include "demix/continuum/commands_2d.hpp"
#include "demix/continuum/projection.hpp"

using namespace continuum_cases;

namespace {

/// Gives option `name` the value `value`, as if on the command line.
template <class T, class V>
void given(dc::OptionFile& keys, const std::string& name, T& var, V value) {
  var = value;
  keys.bind(name, var, [] { return true; });
}

/// `continuum solve2d --config CONFIG` (with the --out, --mobility of `o`).
Result solve2d(const std::string& config, const dc::Solve2dOverrides& o = {}) {
  return call_library([&](std::ostream& out) { dc::solve2d_command(dc::load_solve2d_config(config, o), out); });
}

/// `continuum solve --width 0.06 --cells 12 --profile PROFILE --q 4.5e-3 --D 1e-5 --t-end 2
/// --t-out 1 --dt 0.1 --out OUT`.
Result solve_profile(const std::string& profile, const std::string& out_file) {
  dc::SolveArgs a;
  given(a.keys, "--width", a.width, 0.06);
  given(a.keys, "--cells", a.cells, 12);
  given(a.keys, "--q", a.q, 4.5e-3);
  given(a.keys, "--D", a.d, 1e-5);
  a.prof.profile = profile;
  a.t_end = 2.0;
  a.t_out = 1.0;
  a.dt = 0.1;
  a.out = out_file;
  return call_library([&](std::ostream& out) { out << dc::solve_command(a); });
}

/// `continuum fit --map MAP --species large --q0 Q0 --D0 D0` (the rest of `a` set by the caller).
std::unique_ptr<dc::FitArgs> fit_args(const std::string& map, double q0, double d0) {
  auto a = std::make_unique<dc::FitArgs>();
  given(a->keys, "--map", a->map, map);
  given(a->keys, "--species", a->species, "large");
  given(a->keys, "--q0", a->q0, q0);
  given(a->keys, "--D0", a->d0, d0);
  return a;
}

Result fit(const dc::FitArgs& a) {
  return call_library([&](std::ostream& out) { out << dc::fit_command(a).dump(2) << '\n'; });
}

/// `continuum fit2d --map MAP --species large --q0 Q0 --D0 D0` (the rest of `a` set by the caller).
std::unique_ptr<dc::Fit2dArgs> fit2d_args(const std::string& map, double q0, double d0) {
  auto a = std::make_unique<dc::Fit2dArgs>();
  given(a->keys, "--map", a->map, map);
  given(a->keys, "--species", a->species, "large");
  given(a->keys, "--q0", a->q0, q0);
  given(a->keys, "--D0", a->d0, d0);
  return a;
}

Result fit2d(const dc::Fit2dArgs& a) {
  return call_library([&](std::ostream& out) { out << dc::fit2d_command(a).dump(2) << '\n'; });
}

class ContinuumCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(test_dir());
    fs::current_path(test_dir());  // the configurations name their files relative to it
  }
};

}  // namespace

TEST_F(ContinuumCommands, FitsAnAnalyzeMapWithEmptyBinsWithinTheReportedErrors) {
  const int missing = write_analyze_map("map.csv");
  // Start a factor 2 away; rho and sigma_k_yy come from the map's own time averages.
  auto args = fit_args("map.csv", 2.25e-3, 2e-5);
  args->residuals = "res.csv";
  args->boot.bootstrap = 40;
  const Result r = fit(*args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::printf("q = %.5e ± %.2e (truth %.2e), D = %.5e ± %.2e (truth %.1e), residual_std %.4f\n", j["q"].get<double>(),
              j["q_std_error"].get<double>(), kQ, j["D"].get<double>(), j["D_std_error"].get<double>(), kD,
              j["residual_std"].get<double>());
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
  auto blocks = [](int seed) {
    auto a = fit_args("map.csv", 4.5e-3, 1e-5);
    a->boot = {12, 3, seed, "blocks"};
    return fit(*a);
  };
  const Result b1 = blocks(5), b2 = blocks(5), b3 = blocks(6);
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
}

TEST_F(ContinuumCommands, Solve2dRunsOnAnAnalyzeGrid) {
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
           << demix::format17(0.004 * k) << ',' << demix::format17(0.004 * (k + 1)) << ','
           << demix::format17(0.004 * k + 0.002) << ",0.6," << demix::format17(sk) << ",0,0\n";
  }
  write("cells.csv", grid.str());
  write("profile12.csv", prof.str());
  write("s2g.toml",
        "[grid]\nx = [-0.03, 0.03]\nnx = 12\nz = [0.0, 0.012]\nnz = 3\n[model]\nq = 4.5e-3\nD = 1e-5\n"
        "[fields]\ngrid = \"cells.csv\"\n[time]\nt_end = 2.0\nt_out = 1.0\n[output]\nfile = \"grid2d.csv\"\n");
  const Result r = solve2d("s2g.toml");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(solve_profile("profile12.csv", "grid1d.csv").code, 0);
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
  write("s2e.toml",
        "[grid]\nx = [-0.03, 0.03]\nnx = 12\nz = [0.0, 0.012]\nnz = 3\n[model]\nD = 1e-5\n"
        "[fields]\ngrid = \"cells_empty.csv\"\n[time]\nt_end = 1.0\n[output]\nfile = \"e.csv\"\n");
  const Result e = solve2d("s2e.toml");
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("cells_empty.csv:3: density 0 kg/m^3 is not > 0"), std::string::npos) << e.err;
}

TEST_F(ContinuumCommands, Solve2dTakesThePolarFlowOfAnRzGrid) {
  // An analyze --grid r,z file of the circular cell's annulus carries the polar mean flow (u_r,
  // w_mix), here noisy and compacting: solve2d projects it in the axisymmetric metric (discrete
  // divergence ≈ 0, no wall flux), conserves ∫φ r dr dz and keeps φ in [0, 1]; flow = false
  // drops it.
  std::mt19937 rng(7);
  auto sigma = [](double r) { return 0.01 + 0.5 * std::exp(-(r - 0.12) * (r - 0.12) / 1e-4); };
  const std::string grid =
      noisy_compacting_grid("r_lo,r_hi,r_center,z_lo,z_hi,z_center,f_mix,sigma_k_zz,u_r,u_theta,w_mix", 0.095, 0.002,
                            0.003, sigma, ",0.05", rng);
  write("rz.csv", grid);
  const std::string base =
      "[grid]\ngeometry = \"axisymmetric\"\nx = [0.095, 0.145]\nnx = 10\nz = [0.002, 0.014]\nnz = 4\n"
      "[model]\nq = 0.002\nD = 1e-6\n[fields]\ngrid = \"rz.csv\"\nsigma = \"sigma_k_zz\"\n";
  write("rzp.toml", base + "[time]\nt_end = 5.0\nt_out = 1.0\n[output]\nfile = \"rzp.csv\"\nreport = \"rzp.json\"\n");
  write("rzn.toml", base +
                        "flow = false\n[time]\nt_end = 5.0\nt_out = 1.0\n[output]\nfile = \"rzn.csv\"\n"
                        "report = \"rzn.json\"\n");
  const Result p = solve2d("rzp.toml");
  ASSERT_EQ(p.code, 0) << p.err;
  const nlohmann::json jp = nlohmann::json::parse(slurp(test_dir() / "rzp.json"));
  expect_projected_conservative_and_bounded(jp);
  const Result n = solve2d("rzn.toml");
  ASSERT_EQ(n.code, 0) << n.err;
  const nlohmann::json jn = nlohmann::json::parse(slurp(test_dir() / "rzn.json"));
  EXPECT_NE(jn["flow"], "projected");
  EXPECT_FALSE(jn.contains("projection"));
  // The flow moves material: the two solutions differ.
  const demix::CsvTable a = demix::CsvTable::read((test_dir() / "rzp.csv").string());
  const demix::CsvTable b = demix::CsvTable::read((test_dir() / "rzn.csv").string());
  ASSERT_EQ(a.rows(), b.rows());
  double diff = 0.0;
  for (std::size_t r = 0; r < a.rows(); ++r)
    diff = std::max(diff, std::abs(a.column("phi_l")[r] - b.column("phi_l")[r]));
  EXPECT_GT(diff, 1e-6);
}

TEST_F(ContinuumCommands, Solve2dProjectsANoisyAnalyzeGridFlow) {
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
  write("nr.toml", base +
                       "project_flow = false\n[time]\nt_end = 5.0\nt_out = 1.0\n[output]\nfile = \"nr.csv\"\n"
                       "report = \"nr.json\"\n");
  const Result p = solve2d("np.toml");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_NE(p.err.find("solve2d: flow projection removed"), std::string::npos) << p.err;
  const nlohmann::json jp = nlohmann::json::parse(slurp(test_dir() / "np.json"));
  expect_projected_conservative_and_bounded(jp);
  const Result r = solve2d("nr.toml");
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
  ASSERT_EQ(solve2d("nf0.toml").code, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(test_dir() / "nf.json"))["flow"], "cells");
  ASSERT_EQ(solve2d("nf1.toml").code, 0);
  const nlohmann::json jf = nlohmann::json::parse(slurp(test_dir() / "nf.json"));
  EXPECT_EQ(jf["flow"], "projected");
  EXPECT_LT(jf["projection"]["divergence_after"].get<double>(), 1e-12);
  // Uniform φ0, no segregation: a divergence-free flow keeps φ uniform.
  EXPECT_NEAR(jf["phi_min"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(jf["phi_max"].get<double>(), 0.5, 1e-12);
  // project_flow without a cell field is refused.
  write("nb.toml",
        "[grid]\nx = [-0.03, 0.03]\nnx = 8\nz = [0.0, 0.04]\nnz = 4\n[model]\nD = 1e-5\n"
        "[fields]\nsigma_k_exp = [5.0, 60.0]\nrho = 1500.0\nproject_flow = true\n[time]\nt_end = 1.0\n"
        "[output]\nfile = \"nb.csv\"\n");
  const Result b = solve2d("nb.toml");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("project_flow: only with grid"), std::string::npos) << b.err;
}

TEST_F(ContinuumCommands, Fit2dRecoversTheParametersOfAnAnalyzeGridMap) {
  // The r-z map of write_rz_grid_map with q = 2e-3 s, D = 2e-6 m^2/s, s_g = 2e-4 m/s, noise 0.03.
  dc::Model2DParams truth;
  truth.q = 2e-3;
  truth.diffusivity = 2e-6;
  truth.gravity_speed = 2e-4;
  write_rz_grid_map("grid.csv", truth, 0.03, 11);
  auto args = fit2d_args("grid.csv", 1e-3, 4e-6);
  args->s0 = 1e-4;
  args->fit_gravity = true;
  args->start.phi0 = 0.5;
  args->start.dt = 0.5;
  args->boot.bootstrap = 10;
  args->residuals = "res2d.csv";
  const Result r = fit2d(*args);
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
  auto medium = fit2d_args("grid.csv", 1e-3, 4e-6);
  medium->species = "medium";
  const Result bad = fit2d(*medium);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("no column 'phi_medium'"), std::string::npos) << bad.err;
}

TEST_F(ContinuumCommands, Solve2dShearMobilityFreezesTheRigidPart) {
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
           mobility + "[time]\nt_end = 20.0\nt_out = 2.0\n[output]\nfile = \"" + name + ".csv\"\nreport = \"" + name +
           ".json\"\n";
  };
  write("mob.toml", config("mobility = \"shear\"\n", "mob"));
  write("none.toml", config("", "none"));
  write("cli.toml", config("", "cli"));
  for (const auto& [file, cli_mobility] :
       std::vector<std::pair<std::string, std::string>>{{"mob.toml", ""}, {"none.toml", ""}, {"cli.toml", "shear"}}) {
    const Result r = solve2d(file, {"", cli_mobility});  // "shear": as --mobility shear
    ASSERT_EQ(r.code, 0) << file << ": " << r.err;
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
  const Result e = solve2d("rigid.toml");
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("does not shear"), std::string::npos) << e.err;
}

TEST_F(ContinuumCommands, Solve2dWithTheFittedShearMobilityReproducesFit2d) {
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
  auto args = fit2d_args("map.csv", 1e-3, 3e-6);
  args->s0 = 5e-4;
  args->fit_gravity = true;
  args->mobility = "shear";
  args->start.phi0 = 0.5;
  args->start.dt = 0.2;
  args->boot.bootstrap = 0;
  args->residuals = "res.csv";
  const Result fit = fit2d(*args);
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
    const Result r = solve2d(name + ".toml");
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
