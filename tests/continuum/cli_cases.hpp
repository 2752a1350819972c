#pragma once
// Test support shared by the tests of `demix continuum` (test_cli.cpp runs the binary,
// test_commands.cpp and test_config.cpp call the library): a directory per test, and the
// synthetic inputs in the formats of `demix analyze` (a --window map along y, --grid files with a
// noisy compacting mean flow, an r-z --window map of the split-bottom annulus).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "demix/continuum/fit.hpp"
#include "demix/continuum/fit2d.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace continuum_cases {

namespace dc = demix::continuum;
namespace fs = std::filesystem;

/// A directory of the running test's own: ctest runs the tests side by side.
inline fs::path test_dir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return fs::temp_directory_path() / "demix_continuum_cli_test" /
         (std::string(info->test_suite_name()) + "." + info->name());
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write(const std::string& name, const std::string& text) { std::ofstream(test_dir() / name) << text; }

/// The exit code of a command and its two streams.
struct Result {
  int code = -1;
  std::string out, err;
};

/// Runs `f(out)` in-process as `demix` runs a command: an InputError gives code 2 and
/// "demix: error: WHAT" on `err`, after whatever the call wrote to stderr (captured).
template <class F>
Result call_library(F f) {
  Result r;
  std::ostringstream out;
  std::string error;
  ::testing::internal::CaptureStderr();
  try {
    f(out);
    r.code = 0;
  } catch (const demix::InputError& e) {
    r.code = 2;
    error = std::string("demix: error: ") + e.what() + "\n";
  }
  r.err = ::testing::internal::GetCapturedStderr() + error;
  r.out = out.str();
  return r;
}

// Truth of the synthetic map: the chute-like profile σ^k_yy = A e^{B|y|}, f_mix = 0.6 (ρ = 2520 f).
inline constexpr double kWidth = 0.06, kA = 5.0, kB = 60.0, kF = 0.6, kQ = 4.5e-3, kD = 1e-5, kNoise = 0.02;
inline constexpr int kCells = 30, kWindows = 15;
inline constexpr double kWindow = 0.4;  // s: window centres 0.2, 0.6, …, 5.8

/// Whether bin j is empty in window k: the two outermost bins in the first two windows, and a
/// few inside.
inline bool empty_cell(int k, int j) {
  return ((j == 0 || j == kCells - 1) && k < 2) || (k == 6 && j == 11) || (k == 9 && (j == 3 || j == 20));
}

/// Writes an analyze-format map (t, bin_lo, bin_hi, bin_center, f_mix, f_<s>, phi_<s>,
/// sigma_k_yy, sigma_k_yy_<s> for s = small, large): φ^large from the solver plus Gaussian noise;
/// empty cells as analyze writes them (f = 0, φ and σ^k nan). The truth is solved with the profile
/// the map implies: its time means, where an empty window counts 0 (as `fit` averages).
/// Returns the number of empty cells.
inline int write_analyze_map(const std::string& name) {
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
      csv << demix::format17(grid.times[static_cast<std::size_t>(k)]) << ',' << demix::format17(y - 0.5 * h) << ','
          << demix::format17(y + 0.5 * h) << ',' << demix::format17(y) << ',';
      if (empty_cell(k, j)) {
        ++missing;
        csv << "0,0,0,nan,nan,nan,nan,nan\n";
        continue;
      }
      const double phi =
          std::clamp(m.phi[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] + normal(rng), 0.0, 1.0);
      csv << demix::format17(kF) << ',' << demix::format17(kF * (1 - phi)) << ',' << demix::format17(kF * phi) << ','
          << demix::format17(1 - phi) << ',' << demix::format17(phi) << ',' << demix::format17(sk) << ','
          << demix::format17(0.6 * sk) << ',' << demix::format17(0.4 * sk) << '\n';
    }
  write(name, csv.str());
  return missing;
}

// The cells of an `analyze --grid` file: 10 × 4 cells of 5 mm from x0 and dz from z0, f_mix 0.6,
// σ^k(x) and a noisy, compacting mean flow (u_x ~ 1e-3 N(0, 1), w ~ −1e-3 + 1e-3 N(0, 1) m/s,
// drawn in that order per cell); `between` is written between the two velocity columns.
inline std::string noisy_compacting_grid(const std::string& header, double x0, double z0, double dz,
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
           << demix::format17(1e-3 * noise(rng)) << between << ',' << demix::format17(-1e-3 + 1e-3 * noise(rng))
           << '\n';
  }
  return grid.str();
}

/// The report of a solve2d run on one of the noisy, compacting grids: the flow was projected (a
/// divergence above 0.1 before, below 1e-12 after, 30–100 % of it removed), ∫φ kept to 1e-12 and
/// φ in [0, 1].
inline void expect_projected_conservative_and_bounded(const nlohmann::json& report) {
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
          csv << demix::format17(times[w]) << ',' << demix::format17(r - 0.5 * dx) << ','
              << demix::format17(r + 0.5 * dx) << ',' << demix::format17(r) << ',' << demix::format17(z - 0.5 * dz)
              << ',' << demix::format17(z + 0.5 * dz) << ',' << demix::format17(z) << ",0.6,"
              << demix::format17(phi[w][c]) << ',' << demix::format17(1 - phi[w][c]) << ','
              << demix::format17(f.sigma_k[c]) << ",0,0\n";
        }
    write(name, csv.str());
  }
};

/// Writes `name`: the map of RzCase over 10 windows of 3 s with phi_large from the 2-D solver with
/// `truth` plus white noise of standard deviation `noise`.
inline void write_rz_grid_map(const std::string& name, const dc::Model2DParams& truth, double noise,
                              std::uint64_t seed) {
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

/// The streamwise velocity of the sheared y-z grids below: rigid at -V for cells i <= lo, at +V
/// for i >= hi, linear in between (the parallel split-bottom cell's halves and its shear band).
inline double band_velocity(int i, int lo, int hi, double v) {
  return v * std::clamp(2.0 * (i - lo) / (hi - lo) - 1.0, -1.0, 1.0);
}

/// One row of an analyze --grid y,z file (y outer, z inner; 5 mm x 2 mm cells from (y0, 2 mm)):
/// the bin edges and centres, then `rest`.
inline std::string grid_row(double y0, int i, int k, const std::string& rest) {
  const double y = y0 + (i + 0.5) * 0.005, z = 0.002 + (k + 0.5) * 0.002;
  return demix::format17(y - 0.0025) + ',' + demix::format17(y + 0.0025) + ',' + demix::format17(y) + ',' +
         demix::format17(z - 0.001) + ',' + demix::format17(z + 0.001) + ',' + demix::format17(z) + ',' + rest + '\n';
}

}  // namespace continuum_cases
