// Atomic file writes (core/atomic_file.hpp): the target holds either its old or its new
// contents, the temporary file lives beside it and never outlives a call, and a failure names
// the path and the operating system's reason.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"

namespace fs = std::filesystem;

namespace {

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demix-atomic-file-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  /// Names of the files in the test folder.
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

  fs::path dir_;
};

TEST_F(AtomicFile, WritesTheExactBytesAndLeavesNoTemporaryFile) {
  const std::string bytes = std::string("a,b\n1,2\n") + '\0' + "\xff tail without newline";
  demix::write_file_atomically(dir_ / "t.csv", bytes);
  EXPECT_EQ(slurp(dir_ / "t.csv"), bytes);
  EXPECT_EQ(files(), std::vector<std::string>{"t.csv"});
}

TEST_F(AtomicFile, ReplacesAnExistingFileWhole) {
  demix::write_file_atomically(dir_ / "t.txt", std::string(10000, 'x'));
  demix::write_file_atomically(dir_ / "t.txt", "short\n");
  EXPECT_EQ(slurp(dir_ / "t.txt"), "short\n");
  demix::write_file_atomically(dir_ / "t.txt", "");
  EXPECT_TRUE(fs::exists(dir_ / "t.txt"));
  EXPECT_EQ(fs::file_size(dir_ / "t.txt"), 0u);
  EXPECT_EQ(files(), std::vector<std::string>{"t.txt"});
}

TEST_F(AtomicFile, TheTemporaryNameIsBesideTheTargetNamedAfterItAndUnique) {
  const fs::path target = dir_ / "snapshots.h5";
  const fs::path a = demix::temp_path_for(target), b = demix::temp_path_for(target);
  EXPECT_EQ(a.parent_path(), dir_);
  EXPECT_TRUE(a.filename().string().starts_with("snapshots.h5.")) << a;
  EXPECT_EQ(a.extension(), ".tmp") << a;  // what `demix resume` and the run-directory checks remove
  EXPECT_NE(a, b);
  EXPECT_EQ(demix::temp_path_for("thermo.csv").parent_path(), fs::path());
}

TEST_F(AtomicFile, AMissingFolderIsAFileErrorNamingThePathAndTheReason) {
  const fs::path target = dir_ / "no-such-folder" / "t.csv";
  try {
    demix::write_file_atomically(target, "x\n");
    FAIL() << "wrote into a missing folder";
  } catch (const demix::FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot write '" + target.string() + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
  EXPECT_TRUE(files().empty());
}

TEST_F(AtomicFile, AFailedRenameKeepsTheTargetAndRemovesTheTemporaryFile) {
  // A non-empty folder cannot be replaced by a file: the rename fails after the data are written.
  fs::create_directories(dir_ / "busy" / "inside");
  try {
    demix::write_file_atomically(dir_ / "busy", "new\n");
    FAIL() << "replaced a folder by a file";
  } catch (const demix::FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot write '" + (dir_ / "busy").string() + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("renaming"), std::string::npos) << what;
  }
  EXPECT_TRUE(fs::is_directory(dir_ / "busy" / "inside"));
  EXPECT_EQ(files(), std::vector<std::string>{"busy"});
}

TEST_F(AtomicFile, PublishMovesAFinishedTemporaryFileIntoPlace) {
  const fs::path target = dir_ / "part-00000.h5";
  const fs::path tmp = demix::temp_path_for(target);
  { std::ofstream(tmp) << "frames\n"; }
  demix::publish(tmp, target);
  EXPECT_EQ(slurp(target), "frames\n");
  EXPECT_EQ(files(), std::vector<std::string>{"part-00000.h5"});
  // A FileError is an InputError: the command line reports it with exit code 2.
  const fs::path missing = demix::temp_path_for(target);
  EXPECT_THROW(demix::publish(missing, dir_ / "x" / "y"), demix::InputError);
}

}  // namespace
