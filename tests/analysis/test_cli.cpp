// `demix analyze` on bad input: exit code 2, a message naming the file, frame and line, and no
// output file.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "../support/cli.hpp"

namespace fs = std::filesystem;
using demix::test_support::run_demix;
using demix::test_support::shell_quote;

namespace {

const fs::path kDir = fs::temp_directory_path() / ("demix_test_analyze_cli_" + std::to_string(getpid()));

/// `demix analyze ARGS`; `err` gets its standard error.
int run(const std::string& args, std::string& err) { return run_demix(DEMIX_BIN, "analyze " + args, kDir, err); }

}  // namespace

TEST(AnalyzeCommand, BadInputExitsWithCode2) {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  const fs::path dump = kDir / "trunc.dump";
  std::ofstream(dump) << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                         "ITEM: ATOMS id type radius x y z vx vy vz\n1 1 0.001 0.5 0.5 0.5 0 0 0\n";
  const fs::path out = kDir / "p.csv";
  std::string err;
  EXPECT_EQ(run(shell_quote(dump) + " --axis y --bins 4 --range 0 1 --out " + shell_quote(out), err), 2);
  EXPECT_NE(err.find("trunc.dump: LAMMPS dump frame 0 (timestep 0), line 11: file ends"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  // Bad options: no bins, an empty range, an unknown axis.
  std::ofstream(kDir / "ok.dump")
      << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
         "ITEM: ATOMS id type radius x y z vx vy vz\n1 1 0.001 0.5 0.5 0.5 0 0 0\n";
  const std::string ok = shell_quote(kDir / "ok.dump");
  EXPECT_EQ(run(ok + " --axis y --bins 0 --range 0 1 --out " + shell_quote(out), err), 2);
  EXPECT_NE(err.find("--bins 0: must be >= 1"), std::string::npos) << err;
  EXPECT_EQ(run(ok + " --axis y --bins 3 --range 1 0 --out " + shell_quote(out), err), 2);
  EXPECT_EQ(run(ok + " --axis q --bins 3 --range 0 1 --out " + shell_quote(out), err), 2);
  EXPECT_NE(err.find("--axis 'q'"), std::string::npos) << err;
  EXPECT_EQ(run(ok + " --axis y --bins 3 --range 0 1 --from 5 --to 6 --out " + shell_quote(out), err), 2);
  EXPECT_NE(err.find("no frame with"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  // And a good run writes the CSV with nan for undefined means.
  EXPECT_EQ(run(ok + " --axis y --bins 2 --range 0 1 --species 1=small --out " + shell_quote(out), err), 0) << err;
  std::ifstream in(out);
  std::string header, row0;
  std::getline(in, header);
  std::getline(in, row0);
  EXPECT_NE(header.find("f_small"), std::string::npos);
  EXPECT_EQ(row0.rfind("0,0.5,0.25,", 0), 0u) << row0;
  EXPECT_EQ(run(ok + " --axis y --bins 4 --range 0 1 --out " + shell_quote(out), err), 0) << err;
  std::ifstream in4(out);
  std::getline(in4, header);
  std::getline(in4, row0);
  EXPECT_EQ(row0.rfind("0,0.25,0.125,0,0,", 0), 0u) << row0;  // empty bin: f = 0
  EXPECT_NE(row0.find(",nan,"), std::string::npos) << row0;   // and undefined means
}
