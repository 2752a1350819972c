// `demix analyze` options of docs/analysis.md "Space–time maps", "z-range", "Grids", "Rheology",
// "Kernel stress", "Momentum balance": a good run and the bad-input cases (exit code 2, nothing
// written).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "../support/cli.hpp"

namespace fs = std::filesystem;
using demix::test_support::csv_column;
using demix::test_support::run_demix;
using demix::test_support::shell_quote;

namespace {

const fs::path kDir = fs::temp_directory_path() / ("demix_test_analyze_fields_" + std::to_string(getpid()));

/// `demix analyze ARGS`; `err` gets its standard error.
int run(const std::string& args, std::string& err) { return run_demix(DEMIX_BIN, "analyze " + args, kDir, err); }

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

/// A LAMMPS dump of `frames` frames (steps 0, 100, 200, …) of 8 atoms in a periodic unit box,
/// moving with velocities that change from frame to frame.
fs::path write_dump(int frames) {
  const fs::path p = kDir / "atoms.dump";
  std::ofstream out(p);
  for (int f = 0; f < frames; ++f) {
    out << "ITEM: TIMESTEP\n"
        << 100 * f << "\nITEM: NUMBER OF ATOMS\n8\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
        << "ITEM: ATOMS id type radius x y z vx vy vz\n";
    for (int i = 0; i < 8; ++i) {
      const double x = 0.125 + 0.25 * (i % 4), y = 0.1 + 0.1 * i + 0.01 * f, z = 0.5;
      out << i + 1 << ' ' << 1 + i % 2 << " 0.04 " << x << ' ' << y << ' ' << z << ' ' << 0.1 * f + 0.01 * i << ' '
          << -0.02 * f << " 0.3\n";
    }
  }
  return p;
}

}  // namespace

TEST(AnalyzeFields, WindowMapRowsEqualSingleWindowRuns) {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  const std::string dump = shell_quote(write_dump(10));  // t = 0, 0.1, …, 0.9 s with --dt 1e-3
  const std::string common = dump + " --dt 1e-3 --axis y --bins 4 --range 0 1 --species 1=small,2=large ";
  std::string err;
  const fs::path map = kDir / "map.csv";
  ASSERT_EQ(run(common + "--window 0.25 --out " + shell_quote(map), err), 0) << err;
  const auto m = lines(map);
  ASSERT_EQ(m.size(), 1u + 4u * 4u);
  EXPECT_EQ(m[0].rfind("t,bin_lo,bin_hi,bin_center,f_mix,f_small,f_large,phi_small,phi_large,", 0), 0u) << m[0];
  // Window k as a single run gives the same numbers, t prepended.
  const char* from_to[4] = {"--from 0 --to 0.24", "--from 0.25 --to 0.49", "--from 0.5 --to 0.74",
                            "--from 0.75 --to 0.9"};
  const char* centre[4] = {"0.125", "0.375", "0.625", "0.875"};
  for (int k = 0; k < 4; ++k) {
    const fs::path one = kDir / "one.csv";
    ASSERT_EQ(run(common + from_to[k] + " --out " + shell_quote(one), err), 0) << err;
    const auto s = lines(one);
    ASSERT_EQ(s.size(), 5u);
    EXPECT_EQ(std::string("t,").append(s[0]), m[0]);
    for (std::size_t r = 1; r < 5; ++r)
      EXPECT_EQ(std::string(centre[k]).append(",").append(s[r]), m[4 * static_cast<std::size_t>(k) + r]);
  }
  // Without --window the CSV is the single-window one (no t column).
  const fs::path all = kDir / "all.csv";
  ASSERT_EQ(run(common + "--out " + shell_quote(all), err), 0) << err;
  EXPECT_EQ(lines(all)[0].rfind("bin_lo,bin_hi,bin_center,f_mix,", 0), 0u);
  // Bad input: a negative window, a window span without frames.
  const fs::path bad = kDir / "bad.csv";
  EXPECT_EQ(run(common + "--window -0.1 --out " + shell_quote(bad), err), 2);
  EXPECT_NE(err.find("--window -0.1: must be > 0"), std::string::npos) << err;
  EXPECT_EQ(run(common + "--window 0.1 --from 2 --to 3 --out " + shell_quote(bad), err), 2);
  EXPECT_NE(err.find("no window of 0.1 s has a frame"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(bad));
}

TEST(AnalyzeFields, GridAndZRange) {
  fs::create_directories(kDir);
  const std::string dump = shell_quote(write_dump(2));
  const double ball = 4.0 / 3.0 * std::numbers::pi * 0.04 * 0.04 * 0.04;
  std::string err;
  // y–z cells of 0.25 × 0.5 × 1 (the box's x length): Σ f_mix V = the 8 spheres' volume; the
  // plane z = 0.5 through their centres splits each in half between the two rows.
  const fs::path grid = kDir / "grid.csv";
  ASSERT_EQ(run(dump + " --grid y,z --bins 4 --range 0 1 --bins2 2 --range2 0 1 --out " + shell_quote(grid), err), 0)
      << err;
  EXPECT_EQ(lines(grid)[0].rfind("y_lo,y_hi,y_center,z_lo,z_hi,z_center,f_mix,", 0), 0u) << lines(grid)[0];
  const auto f = csv_column(grid, "f_mix"), zc = csv_column(grid, "z_center");
  ASSERT_EQ(f.size(), 8u);
  double lower = 0.0, upper = 0.0;
  for (std::size_t k = 0; k < 8; ++k) (zc[k] < 0.5 ? lower : upper) += f[k] * 0.125;
  EXPECT_NEAR(lower, 4 * ball, 1e-9 * ball);
  EXPECT_NEAR(upper, 4 * ball, 1e-9 * ball);
  // Shells about (0.5, 0.5) restricted to 0.45 < z < 0.5: half of every sphere, over the shells.
  const fs::path zr = kDir / "zr.csv";
  ASSERT_EQ(
      run(dump + " --axis r --bins 7 --range 0 0.7 --center 0.5 0.5 --z-range 0.45 0.5 --out " + shell_quote(zr), err),
      0)
      << err;
  EXPECT_EQ(lines(zr)[0].rfind("bin_lo,bin_hi,bin_center,f_mix,", 0), 0u);
  const auto fr = csv_column(zr, "f_mix"), lo = csv_column(zr, "bin_lo"), hi = csv_column(zr, "bin_hi");
  double vr = 0.0;
  for (std::size_t k = 0; k < fr.size(); ++k) vr += fr[k] * std::numbers::pi * (hi[k] * hi[k] - lo[k] * lo[k]) * 0.05;
  EXPECT_NEAR(vr, 4 * ball, 1e-8 * ball);
  // Bad input: exit code 2 and nothing written.
  const fs::path bad = kDir / "bad.csv";
  const std::string b = " --bins 4 --range 0 1 --out " + shell_quote(bad);
  EXPECT_EQ(run(dump + " --grid r,y --bins2 2 --range2 0 1" + b, err), 2);
  EXPECT_NE(err.find("shells (r) pair with z only"), std::string::npos) << err;
  EXPECT_EQ(run(dump + " --grid z,r --bins2 2 --range2 0 1" + b, err), 2);
  EXPECT_NE(err.find("r can only be the first axis"), std::string::npos) << err;
  EXPECT_EQ(run(dump + " --grid y,z" + b, err), 2);
  EXPECT_NE(err.find("--bins2 0: must be >= 1"), std::string::npos) << err;
  EXPECT_EQ(run(dump + " --grid y,z --bins2 2 --range2 1 0" + b, err), 2);
  EXPECT_EQ(run(dump + " --axis y --bins2 2" + b, err), 2);
  EXPECT_NE(err.find("need --grid"), std::string::npos) << err;
  EXPECT_EQ(run(dump + " --axis z --z-range 0 1" + b, err), 2);
  EXPECT_NE(err.find("along z already"), std::string::npos) << err;
  EXPECT_EQ(run(dump + " --axis x --grid y,z --bins2 2 --range2 0 1" + b, err), 2);
  EXPECT_FALSE(fs::exists(bad));
}

TEST(AnalyzeFields, KernelRheologyBalanceOptions) {
  fs::create_directories(kDir);
  const std::string dump = shell_quote(write_dump(2));
  // One contact per step between atoms 1 and 2: F on 1 = (0.2, −0.5, 0) N, l = x_2 − x_1 = (0, 0.1, 0) m.
  const fs::path cdump = kDir / "contacts.dump";
  {
    std::ofstream out(cdump);
    for (int f = 0; f < 2; ++f)
      out << "ITEM: TIMESTEP\n"
          << 100 * f << "\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
          << "ITEM: ENTRIES c_cid[1] c_cid[2] c_cf[1] c_cf[2] c_cf[3] c_cf[4] c_cf[5] c_cf[6] c_cf[7] c_cf[8] c_cf[9]\n"
          << "1 2 0 -0.5 0 0.2 0 0 0 -0.1 0\n";
  }
  const std::string with_contacts = dump + " --contacts " + shell_quote(cdump) + " --axis y --bins 4 --range 0 1 ";
  std::string err;
  const fs::path out = kDir / "k.csv";
  ASSERT_EQ(
      run(with_contacts + "--stress kernel --kernel-width 0.05 --flow x --check-balance --out " + shell_quote(out),
          err),
      0)
      << err;
  const std::string head = lines(out)[0];
  for (const char* c : {",shear_rate,", ",pressure,", ",tau,", ",mu,", ",I,", ",d_mean,", ",dsigma_yx_dy,",
                        ",dsigma_yy_dy,", ",dsigma_yz_dy"})
    EXPECT_NE(head.find(c), std::string::npos) << c << " in " << head;
  // Periodic in y, one whole period: the kernel's Σ σ_yy V_bin is the contact's −F_y l_y = 0.05 N m.
  double yy = 0.0;
  for (double v : csv_column(out, "sigma_c_yy")) yy += v * 0.25;
  EXPECT_NEAR(yy, 0.05, 1e-10);
  // Bad input: exit code 2 with what is wrong.
  const fs::path bad = kDir / "bad.csv";
  const std::string o = " --out " + shell_quote(bad);
  EXPECT_EQ(run(with_contacts + "--stress kernel" + o, err), 2);
  EXPECT_NE(err.find("--kernel-width"), std::string::npos) << err;
  EXPECT_EQ(run(with_contacts + "--kernel-width 0.01" + o, err), 2);
  EXPECT_NE(err.find("--kernel-width is for --stress kernel"), std::string::npos) << err;
  EXPECT_EQ(run(with_contacts + "--stress gauss" + o, err), 2);
  EXPECT_NE(err.find("allowed: branch, point, kernel"), std::string::npos) << err;
  EXPECT_EQ(run(with_contacts + "--flow q" + o, err), 2);
  EXPECT_NE(err.find("--flow 'q' is unknown; allowed: x, y, z, theta"), std::string::npos) << err;
  EXPECT_EQ(run(with_contacts + "--flow y" + o, err), 2);
  EXPECT_NE(err.find("must differ from the binned axis"), std::string::npos) << err;
  EXPECT_EQ(run(dump + " --axis y --bins 4 --range 0 1 --flow x" + o, err), 2);
  EXPECT_NE(err.find("needs the contact stress"), std::string::npos) << err;
  EXPECT_EQ(run(dump + " --axis r --bins 4 --range 0 1 --center 0.5 0.5 --check-balance" + o, err), 2);
  EXPECT_NE(err.find("--check-balance: slab bins"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(bad));
}
