// `demix analyze` of a run in a periodic sector (the circular split-bottom cell, SPEC §2.2): z slabs
// of the sector have the cross-section Θ/2 (R_o² − R_i²) (docs/analysis.md "Sector runs"), with
// Θ, R_i, R_o from the run's config.toml; slabs normal to x or y are refused (exit code 2).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "../support/cli.hpp"
#include "demix/core/particles.hpp"
#include "demix/io/snapshot_writer.hpp"

namespace fs = std::filesystem;
using demix::test_support::csv_column;
using demix::test_support::run_demix;
using demix::test_support::shell_quote;

namespace {

const fs::path kDir = fs::temp_directory_path() / ("demix_test_analyze_sector_" + std::to_string(getpid()));

/// `demix analyze ARGS`; `err` gets its standard error.
int run(const std::string& args, std::string& err) { return run_demix(DEMIX_BIN, "analyze " + args, kDir, err); }

}  // namespace

TEST(AnalyzeSector, ZSlabsOfTheSector) {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  const double theta = 0.1, ri = 0.095, ro = 0.145;
  std::ofstream(kDir / "config.toml")
      << "[run]\nscenario = \"circular_split_bottom\"\nduration = 1.0\ndt = 1e-5\n"
         "[contact]\npreset = \"thesis-soft\"\n"
         "[mixture]\ndiameters = [0.002, 0.003]\nmass_fractions = [0.5, 0.5]\n"
         "[circular_split_bottom]\ninner_radius = 0.095\nouter_radius = 0.145\n"
         "split_radius = 0.121\nomega = 0.15\nsector_angle = 0.1\nfill_height = 0.015\n";
  // Spheres wholly inside the sector radially, at heights 3 … 13 mm.
  demix::Particles p;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> R(ri + 0.003, ro - 0.003), T(0.0, theta), Z(0.003, 0.013);
  double vol = 0.0;
  for (int i = 0; i < 400; ++i) {
    const double r = i % 2 ? 1.5e-3 : 1.0e-3, rr = R(rng), t = T(rng);
    p.add(i, i % 2, r, 2520.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r, {rr * std::cos(t), rr * std::sin(t), Z(rng)},
          {0, 0, 0}, {0, 0, 0});
    vol += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  p.n_owned = p.size();
  {
    demix::SnapshotWriter w(kDir.string(), {"small", "large"});
    w.write(p, 0.0, 0);
    w.close();
  }
  const std::string dir = shell_quote(kDir);
  const fs::path out = kDir / "z.csv";
  std::string err;
  ASSERT_EQ(run(dir + " --axis z --bins 8 --range 0 0.016 --out " + shell_quote(out), err), 0) << err;
  // Σ f V_bin with V_bin = Θ/2 (R_o² − R_i²) Δz: the particles' volume.
  const double vbin = 0.5 * theta * (ro * ro - ri * ri) * 0.002;
  double sum = 0.0;
  for (double f : csv_column(out, "f_mix")) sum += f * vbin;
  EXPECT_NEAR(sum, vol, 1e-8 * vol);
  // --annulus overrides the config's radii (the cross-section changes accordingly).
  ASSERT_EQ(run(dir + " --axis z --bins 8 --range 0 0.016 --annulus 0.09 0.15 --out " + shell_quote(out), err), 0)
      << err;
  sum = 0.0;
  for (double f : csv_column(out, "f_mix")) sum += f * 0.5 * theta * (0.15 * 0.15 - 0.09 * 0.09) * 0.002;
  EXPECT_NEAR(sum, vol, 1e-8 * vol);
  // Shells restricted to a z slab: Σ f V over the shells is the particles' part in the slab.
  const fs::path sh = kDir / "r.csv";
  ASSERT_EQ(run(dir + " --axis r --bins 5 --range 0.095 0.145 --z-range 0 0.016 --out " + shell_quote(sh), err), 0)
      << err;
  const auto fr = csv_column(sh, "f_mix"), lo = csv_column(sh, "bin_lo"), hi = csv_column(sh, "bin_hi");
  sum = 0.0;
  for (std::size_t k = 0; k < fr.size(); ++k) sum += fr[k] * 0.5 * theta * (hi[k] * hi[k] - lo[k] * lo[k]) * 0.016;
  EXPECT_NEAR(sum, vol, 1e-8 * vol);
  // Slabs normal to x or y cut the sector's faces: refused.
  const fs::path bad = kDir / "bad.csv";
  EXPECT_EQ(run(dir + " --axis x --bins 4 --range 0 0.15 --out " + shell_quote(bad), err), 2);
  EXPECT_NE(err.find("periodic sector about z"), std::string::npos) << err;
  EXPECT_EQ(run(dir + " --grid y,z --bins 4 --range 0 0.15 --bins2 2 --range2 0 0.016 --out " + shell_quote(bad), err),
            2);
  EXPECT_FALSE(fs::exists(bad));
}

// Shells of a sector run near θ = 0 in the polar frame (docs/analysis.md "Frames of the
// columns"): rings of both species at the shell centres rotating rigidly at Ω, the small species
// also drifting radially outwards at c_s and the large one inwards at c_l. In every shell u_mix =
// Ω r, T = 0 (species and mixture), and flux_v_<s> is the radial relative flux f_s (c_s − v_mix),
// v_mix = (f_s c_s + f_l c_l)/f_mix [3.21, 3.22] (Cartesian, near θ = 0, v was the azimuthal
// component and the mean rotation counted in T).
TEST(AnalyzeSector, ShellsArePolar) {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  std::ofstream(kDir / "config.toml")
      << "[run]\nscenario = \"circular_split_bottom\"\nduration = 1.0\ndt = 1e-5\n"
         "[contact]\npreset = \"thesis-soft\"\n"
         "[mixture]\ndiameters = [0.002, 0.003]\nmass_fractions = [0.5, 0.5]\n"
         "[circular_split_bottom]\ninner_radius = 0.095\nouter_radius = 0.145\n"
         "split_radius = 0.121\nomega = 0.15\nsector_angle = 0.1\nfill_height = 0.015\n";
  const double theta = 0.1, Om = 0.15, cs = 0.002, cl = -0.001;
  demix::Particles p;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> T(0.0, theta), Z(0.003, 0.013);
  int id = 0;
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < 60; ++i) {
      const int s = i % 2;
      const double r = s ? 1.5e-3 : 1.0e-3, rr = 0.1 + 0.01 * k, t = T(rng);
      const double c = std::cos(t), sn = std::sin(t), ut = Om * rr, ur = s ? cl : cs;
      p.add(id++, s, r, 2520.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r, {rr * c, rr * sn, Z(rng)},
            {ur * c - ut * sn, ur * sn + ut * c, 0.0}, {0, 0, 0});
    }
  p.n_owned = p.size();
  {
    demix::SnapshotWriter w(kDir.string(), {"small", "large"});
    w.write(p, 0.0, 0);
    w.close();
  }
  const fs::path sh = kDir / "r.csv";
  std::string err;
  ASSERT_EQ(run(shell_quote(kDir) + " --axis r --bins 5 --range 0.095 0.145 --out " + shell_quote(sh), err), 0) << err;
  const auto center = csv_column(sh, "bin_center"), u = csv_column(sh, "u_mix"), v = csv_column(sh, "v_mix");
  const auto fs_ = csv_column(sh, "f_small"), fl = csv_column(sh, "f_large"), fm = csv_column(sh, "f_mix");
  const auto fvs = csv_column(sh, "flux_v_small"), fvl = csv_column(sh, "flux_v_large");
  ASSERT_EQ(center.size(), 5u);
  for (const char* col : {"T_mix", "T_small", "T_large", "uu_mix", "uv_mix", "vv_small", "sigma_k_xy", "sigma_k_yy"})
    for (double x : csv_column(sh, col)) EXPECT_LT(std::fabs(x), 1e-25) << col;
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(u[k], Om * center[k], 1e-9 * Om * center[k]) << k;  // 10 digits in the CSV
    const double vm = (fs_[k] * cs + fl[k] * cl) / fm[k];
    EXPECT_NEAR(v[k], vm, 1e-9 * cs) << k;
    EXPECT_NEAR(fvs[k], fs_[k] * (cs - vm), 1e-9 * fs_[k] * cs) << k;
    EXPECT_NEAR(fvl[k], fl[k] * (cl - vm), 1e-9 * fs_[k] * cs) << k;
    EXPECT_GT(fvs[k], 0.0) << k;  // the small species moves outwards relative to the mixture
  }
}
