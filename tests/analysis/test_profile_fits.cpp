// Profile fits (analysis/profile_fits.hpp, docs/analysis.md "Profile fits"): synthetic profiles of
// known parameters are recovered exactly without noise and within their standard errors with
// noise; profiles the model cannot describe are not a result (converged false, NaN); the
// `demix analyze profile-fit` command reads a profile CSV, skips its nan rows and writes the JSON.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "../support/cli.hpp"
#include "demix/analysis/profile_fits.hpp"
#include "demix/core/error.hpp"

using namespace demix::analysis;
namespace fs = std::filesystem;

namespace {

/// 25 bin centres across a chute of width 50 mm, y in (−25, 25) mm.
std::vector<double> chute_bins() {
  std::vector<double> y;
  for (int k = 0; k < 25; ++k) y.push_back(-0.025 + 0.002 * (k + 0.5));
  return y;
}

std::vector<double> with_noise(std::vector<double> v, double sd, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sd);
  for (double& x : v) x += n(rng);
  return v;
}

}  // namespace

// σ^k_yy = A exp(B|y|) (Fig 6.5): A = 3 Pa, B = 120 1/m recovered to 1e-9 without noise; with 2 %
// noise the fit is a result and both lie within 3 standard errors of the truth.
TEST(ProfileFits, ExponentialOfTheDistanceFromTheCentre) {
  const std::vector<double> y = chute_bins();
  std::vector<double> s;
  for (double v : y) s.push_back(3.0 * std::exp(120.0 * std::fabs(v)));
  const CurveFit exact = fit_exp_abs(y, s, 0.0);
  ASSERT_TRUE(exact.converged) << exact.reason;
  EXPECT_NEAR(exact.values[0], 3.0, 1e-9);
  EXPECT_NEAR(exact.values[1], 120.0, 1e-7);
  std::vector<double> noisy = s;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 0.02);
  for (double& v : noisy) v *= 1.0 + n(rng);
  const CurveFit f = fit_exp_abs(y, noisy, 0.0);
  ASSERT_TRUE(f.converged) << f.reason;
  EXPECT_LT(std::fabs(f.values[0] - 3.0), 3.0 * f.errors[0]) << f.errors[0];
  EXPECT_LT(std::fabs(f.values[1] - 120.0), 3.0 * f.errors[1]) << f.errors[1];
  std::printf("exp: A = %.4f ± %.4f (3), B = %.2f ± %.2f (120)\n", f.values[0], f.errors[0], f.values[1], f.errors[1]);
  // A profile centred elsewhere: x0 is the centre the distance is measured from.
  std::vector<double> shifted;
  for (double v : y) shifted.push_back(3.0 * std::exp(-80.0 * std::fabs(v - 0.004)));
  const CurveFit g = fit_exp_abs(y, shifted, 0.004);
  ASSERT_TRUE(g.converged) << g.reason;
  EXPECT_NEAR(g.values[1], -80.0, 1e-7);
}

// σ^c_yy = C − A exp(B|y|) (Fig 6.5): C = 40, A = 2, B = 150 recovered; a straight profile in |y|
// has no finite B (A → ∞, B → 0, ill-conditioned): not a result, NaN.
TEST(ProfileFits, OffsetExponentialAndItsNonResult) {
  const std::vector<double> y = chute_bins();
  std::vector<double> s, line;
  for (double v : y) {
    s.push_back(40.0 - 2.0 * std::exp(150.0 * std::fabs(v)));
    line.push_back(5.0 - 200.0 * std::fabs(v));
  }
  const CurveFit f = fit_offset_exp_abs(y, s, 0.0);
  ASSERT_TRUE(f.converged) << f.reason;
  EXPECT_NEAR(f.values[0], 40.0, 1e-7);
  EXPECT_NEAR(f.values[1], 2.0, 1e-7);
  EXPECT_NEAR(f.values[2], 150.0, 1e-5);
  const CurveFit noisy = fit_offset_exp_abs(y, with_noise(s, 0.2, 3), 0.0);
  ASSERT_TRUE(noisy.converged) << noisy.reason;
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_LT(std::fabs(noisy.values[a] - f.values[a]), 3.0 * noisy.errors[a]) << noisy.names[a];
  }
  const CurveFit straight = fit_offset_exp_abs(y, with_noise(line, 1e-3, 5), 0.0);
  EXPECT_FALSE(straight.converged);
  EXPECT_FALSE(straight.reason.empty());
  for (double v : straight.values) EXPECT_TRUE(std::isnan(v));
  std::printf("offset_exp of a straight line: not a result: %s\n", straight.reason.c_str());
}

// R^{c,l} − R^{k,l} = B φ^s [7.1] (Fig 7.1): B = 0.8 from noisy points, within 3 errors.
TEST(ProfileFits, ProportionalThroughTheOrigin) {
  std::vector<double> phi, d;
  for (int k = 0; k < 12; ++k) {
    phi.push_back(0.1 + 0.07 * k);
    d.push_back(0.8 * phi.back());
  }
  const CurveFit f = fit_proportional(phi, with_noise(d, 0.01, 11));
  ASSERT_TRUE(f.converged) << f.reason;
  EXPECT_LT(std::fabs(f.values[0] - 0.8), 3.0 * f.errors[0]);
  EXPECT_LT(f.errors[0], 0.02);
}

// Wall layering (Fig 6.10): a concentration 0.5 + 0.2 e^{−d/1.5mm} + 0.15 e^{−d/4mm} cos(2π d/2.1mm
// + 0.4) sampled every 0.25 mm over 15 mm from the wall is recovered from a period guess of 2 mm;
// a flat profile has no layers: not a result.
TEST(ProfileFits, WallLayeringRecoversTheLayers) {
  std::vector<double> x, c, flat;
  const double xw = -0.025;
  for (int k = 0; k < 60; ++k) {
    const double d = 0.25e-3 * (k + 0.5);
    x.push_back(xw + d);
    c.push_back(0.5 + 0.2 * std::exp(-d / 1.5e-3) +
                0.15 * std::exp(-d / 4e-3) * std::cos(2.0 * std::numbers::pi * d / 2.1e-3 + 0.4));
    flat.push_back(0.5);
  }
  const CurveFit f = fit_wall_layering(x, c, xw, 2e-3);
  ASSERT_TRUE(f.converged) << f.reason;
  const std::vector<double> truth{0.5, 0.2, 1.5e-3, 0.15, 4e-3, 2.1e-3};
  for (std::size_t a = 0; a < truth.size(); ++a) EXPECT_NEAR(f.values[a], truth[a], 1e-6 * std::fabs(truth[a])) << a;
  EXPECT_NEAR(std::remainder(f.values[6] - 0.4, 2.0 * std::numbers::pi), 0.0, 1e-6);
  const CurveFit none = fit_wall_layering(x, with_noise(flat, 1e-3, 13), xw, 2e-3);
  EXPECT_FALSE(none.converged);
  for (double v : none.values) EXPECT_TRUE(std::isnan(v));
  std::printf("wall_layering of a flat profile: not a result: %s\n", none.reason.c_str());
  EXPECT_THROW(fit_wall_layering(x, c, xw, 0.0), demix::InputError);
}

// The command on a profile CSV as `demix analyze` writes it, with a nan bin: the column
// difference, the range, the JSON keys, the curve CSV and bad input (exit code 2).
TEST(ProfileFits, CommandFitsACsvColumn) {
  const fs::path dir = fs::temp_directory_path() / ("demix_profile_fit_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path csv = dir / "profiles.csv";
  {
    std::ofstream o(csv);
    o << "bin_lo,bin_hi,bin_center,sigma_k_yy,R_c_3mm,R_k_3mm\n";
    const std::vector<double> y = chute_bins();
    for (std::size_t k = 0; k < y.size(); ++k) {
      const double sk = 3.0 * std::exp(120.0 * std::fabs(y[k]));
      o << y[k] - 0.001 << ',' << y[k] + 0.001 << ',' << y[k] << ','
        << (k == 3 ? std::string("nan") : std::to_string(sk)) << ',' << 1.0 + 0.5 * y[k] << ',' << 1.0 << '\n';
    }
  }
  std::string err;
  const fs::path out = dir / "fit.json", curve = dir / "curve.csv";
  const std::string bin = DEMIX_BIN;
  using demix::test_support::shell_quote;
  ASSERT_EQ(
      demix::test_support::run_demix(bin,
                                     "analyze profile-fit " + shell_quote(csv) + " --y sigma_k_yy --model exp --out " +
                                         shell_quote(out) + " --curve " + shell_quote(curve),
                                     dir, err),
      0)
      << err;
  const nlohmann::json j = nlohmann::json::parse(demix::test_support::slurp(out));
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["model"], "exp");
  EXPECT_EQ(j["skipped_rows"].get<int>(), 1);
  EXPECT_EQ(j["points"].get<int>(), 24);
  EXPECT_NEAR(j["parameters"]["B"]["value"].get<double>(), 120.0, 1e-3);
  EXPECT_EQ(demix::test_support::csv_column(curve, "y_fit").size(), 24u);
  // y − minus over a range: R_c − R_k = 0.5 y is a line, fitted by proportional on y > 0.
  ASSERT_EQ(demix::test_support::run_demix(bin,
                                           "analyze profile-fit " + shell_quote(csv) +
                                               " --y R_c_3mm --minus R_k_3mm --model proportional --range 0.001 0.03 "
                                               "--quiet --out " +
                                               shell_quote(out),
                                           dir, err),
            0)
      << err;
  const nlohmann::json p = nlohmann::json::parse(demix::test_support::slurp(out));
  EXPECT_EQ(p["y"], "R_c_3mm - R_k_3mm");
  EXPECT_NEAR(p["parameters"]["B"]["value"].get<double>(), 0.5, 1e-6);
  EXPECT_EQ(p["points"].get<int>(), 12);
  // Bad input: unknown model, unknown column, wall_layering without --period.
  const fs::path bad = dir / "bad.json";
  EXPECT_EQ(
      demix::test_support::run_demix(
          bin, "analyze profile-fit " + shell_quote(csv) + " --y sigma_k_yy --model gauss --out " + shell_quote(bad),
          dir, err),
      2);
  EXPECT_NE(err.find("--model 'gauss' is unknown; allowed: exp, offset_exp, proportional, wall_layering"),
            std::string::npos)
      << err;
  EXPECT_EQ(demix::test_support::run_demix(
                bin, "analyze profile-fit " + shell_quote(csv) + " --y sigma_q --out " + shell_quote(bad), dir, err),
            2);
  EXPECT_NE(err.find("sigma_q"), std::string::npos) << err;
  EXPECT_EQ(demix::test_support::run_demix(bin,
                                           "analyze profile-fit " + shell_quote(csv) +
                                               " --y sigma_k_yy --model wall_layering --out " + shell_quote(bad),
                                           dir, err),
            2);
  EXPECT_NE(err.find("--period"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(dir);
}
