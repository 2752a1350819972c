// `demix analyze` options of docs/analysis.md "Space–time maps", "z-range", "Grids", "Rheology",
// "Kernel stress", "Momentum balance": a good run and the bad-input cases (exit code 2, nothing
// written).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::temp_directory_path() / ("demix_test_analyze_fields_" + std::to_string(getpid()));

/// Single-quoted for the shell (built by append: GCC 12 warns falsely on "'" + s + "'").
std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s.append(p.string());
  s.push_back('\'');
  return s;
}

int run(const std::string& args, std::string& err) {
  const fs::path log = kDir / "stderr.txt";
  const int rc = std::system(("'" DEMIX_BIN "' analyze " + args + " 2> '" + log.string() + "'").c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  err = s.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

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
    out << "ITEM: TIMESTEP\n" << 100 * f << "\nITEM: NUMBER OF ATOMS\n8\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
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
  const std::string dump = q(write_dump(10));  // t = 0, 0.1, …, 0.9 s with --dt 1e-3
  const std::string common = dump + " --dt 1e-3 --axis y --bins 4 --range 0 1 --species 1=small,2=large ";
  std::string err;
  const fs::path map = kDir / "map.csv";
  ASSERT_EQ(run(common + "--window 0.25 --out " + q(map), err), 0) << err;
  const auto m = lines(map);
  ASSERT_EQ(m.size(), 1u + 4u * 4u);
  EXPECT_EQ(m[0].rfind("t,bin_lo,bin_hi,bin_center,f_mix,f_small,f_large,phi_small,phi_large,", 0), 0u) << m[0];
  // Window k as a single run gives the same numbers, t prepended.
  const char* from_to[4] = {"--from 0 --to 0.24", "--from 0.25 --to 0.49", "--from 0.5 --to 0.74", "--from 0.75 --to 0.9"};
  const char* centre[4] = {"0.125", "0.375", "0.625", "0.875"};
  for (int k = 0; k < 4; ++k) {
    const fs::path one = kDir / "one.csv";
    ASSERT_EQ(run(common + from_to[k] + " --out " + q(one), err), 0) << err;
    const auto s = lines(one);
    ASSERT_EQ(s.size(), 5u);
    EXPECT_EQ(std::string("t,").append(s[0]), m[0]);
    for (std::size_t r = 1; r < 5; ++r)
      EXPECT_EQ(std::string(centre[k]).append(",").append(s[r]), m[4 * static_cast<std::size_t>(k) + r]);
  }
  // Without --window the CSV is the single-window one (no t column).
  const fs::path all = kDir / "all.csv";
  ASSERT_EQ(run(common + "--out " + q(all), err), 0) << err;
  EXPECT_EQ(lines(all)[0].rfind("bin_lo,bin_hi,bin_center,f_mix,", 0), 0u);
  // Bad input: a negative window, a window span without frames.
  const fs::path bad = kDir / "bad.csv";
  EXPECT_EQ(run(common + "--window -0.1 --out " + q(bad), err), 2);
  EXPECT_NE(err.find("--window -0.1: must be > 0"), std::string::npos) << err;
  EXPECT_EQ(run(common + "--window 0.1 --from 2 --to 3 --out " + q(bad), err), 2);
  EXPECT_NE(err.find("no window of 0.1 s has a frame"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(bad));
}
