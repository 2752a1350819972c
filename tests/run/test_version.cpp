// `demix --version` and demix::build_info(): the version of CMakeLists.txt, the commit of the
// source tree (or "commit unknown"), the compiler and the build's options; and
// cmake/git_version.cmake, the script that reads the commit at every build.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "../support/cli.hpp"
#include "../support/temp_path.hpp"
#include "demix/core/build_info.hpp"

namespace fs = std::filesystem;
using demix::test_support::shell_quote;

namespace {

struct Result {
  int code;
  std::string out;
};

/// Runs `cmd` through the shell; `out` is its standard output (standard error is dropped).
Result capture(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((cmd + " 2>/dev/null").c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  const int status = pclose(pipe.release());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string git(const fs::path& dir, const std::string& args) {
  const Result r = capture("git -C " + shell_quote(dir) + " " + args);
  EXPECT_EQ(r.code, 0) << "git " << args << " in " << dir;
  return trimmed(r.out);
}

/// The compiler that built this test (the same as the one that built demix), from its own macros.
std::string this_compiler() {
#if defined(__clang__)
  return "Clang " + std::to_string(__clang_major__) + "." + std::to_string(__clang_minor__) + "." +
         std::to_string(__clang_patchlevel__);
#elif defined(__GNUC__)
  return "GCC " + std::to_string(__GNUC__) + "." + std::to_string(__GNUC_MINOR__) + "." +
         std::to_string(__GNUC_PATCHLEVEL__);
#else
  return "";
#endif
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Version, PrintsTheVersionCommitCompilerAndOptions) {
  const Result r = capture(std::string(DEMIX_BINARY) + " --version");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "demix " DEMIX_EXPECTED_VERSION "\n")) << r.out;

  // The commit: that of the source tree when it is a git checkout of its own, else "unknown".
  const fs::path source = fs::canonical(DEMIX_SOURCE_DIR);
  const Result top = capture("git -C " + shell_quote(source) + " rev-parse --show-toplevel");
  const bool checkout = top.code == 0 && fs::canonical(trimmed(top.out)) == source;
  if (checkout) {
    const std::string hash = git(source, "rev-parse --short HEAD");
    ASSERT_FALSE(hash.empty());
    EXPECT_TRUE(contains(r.out, "commit " + hash + "\n") || contains(r.out, "commit " + hash + " (modified)\n"))
        << "expected commit " << hash << " in\n"
        << r.out;
  } else {
    EXPECT_TRUE(contains(r.out, "commit unknown\n")) << r.out;
  }

  EXPECT_TRUE(contains(r.out, "compiler " + this_compiler() + "\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "build type " DEMIX_EXPECTED_BUILD_TYPE "\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "OpenMP " DEMIX_EXPECTED_OPENMP " (_OPENMP " + std::to_string(_OPENMP) + ")\n")) << r.out;
  // The test is compiled with the flags of the libraries (demix_options): the same targets.
#ifdef __AVX512F__
  EXPECT_TRUE(contains(r.out, "AVX-512 yes\n")) << r.out;
#else
  EXPECT_TRUE(contains(r.out, "AVX-512 no\n")) << r.out;
#endif
#ifdef __AVX2__
  EXPECT_TRUE(contains(r.out, "AVX2 yes\n")) << r.out;
#else
  EXPECT_TRUE(contains(r.out, "AVX2 no\n")) << r.out;
#endif
  EXPECT_TRUE(contains(r.out, "sanitizers " DEMIX_EXPECTED_SANITIZERS "\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "Python module " DEMIX_EXPECTED_PYTHON "\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "MPI no\n")) << r.out;
}

TEST(Version, BuildInfoIsWhatTheCommandPrints) {
  const Result r = capture(std::string(DEMIX_BINARY) + " --version");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, demix::build_info_text() + "\n");
  const demix::BuildInfo& info = demix::build_info();
  EXPECT_EQ(info.version, DEMIX_EXPECTED_VERSION);
  EXPECT_EQ(info.compiler, this_compiler());
  EXPECT_FALSE(info.commit.empty());
  EXPECT_FALSE(info.mpi);
}

// ---- cmake/git_version.cmake on scratch trees -------------------------------------------------

namespace {

class GitVersionScript : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = demix::test_support::unique_temp_path("demix-git-version");
    fs::remove_all(root_);
    fs::create_directories(root_ / "repo");
    header_ = root_ / "git_version.hpp";
  }
  void TearDown() override { fs::remove_all(root_); }

  /// A repository with one committed file.
  fs::path make_repo() {
    const fs::path repo = root_ / "repo";
    git(repo, "init -q");
    git(repo, "config user.email test@example.org");
    git(repo, "config user.name test");
    std::ofstream(repo / "a.txt") << "one\n";
    git(repo, "add a.txt");
    git(repo, "commit -q -m first");
    return repo;
  }

  /// Runs the script for `source`; returns the header it wrote.
  std::string run_script(const fs::path& source, const std::string& extra = "") {
    const Result r = capture(shell_quote(DEMIX_CMAKE_COMMAND) + " -DSOURCE_DIR=" + shell_quote(source) + " -DOUTPUT=" +
                             shell_quote(header_) + " " + extra + " -P " + shell_quote(DEMIX_GIT_VERSION_SCRIPT));
    EXPECT_EQ(r.code, 0);
    std::ifstream in(header_);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  fs::path root_;
  fs::path header_;
};

}  // namespace

TEST_F(GitVersionScript, ACleanTreeGivesItsCommitUnmodified) {
  const fs::path repo = make_repo();
  const std::string header = run_script(repo);
  EXPECT_TRUE(contains(header, "#define DEMIX_GIT_COMMIT \"" + git(repo, "rev-parse --short HEAD") + "\"\n")) << header;
  EXPECT_TRUE(contains(header, "#define DEMIX_GIT_MODIFIED 0\n")) << header;
}

TEST_F(GitVersionScript, AnUncommittedChangeIsMarkedModified) {
  const fs::path repo = make_repo();
  std::ofstream(repo / "a.txt") << "two\n";
  std::string header = run_script(repo);
  EXPECT_TRUE(contains(header, "#define DEMIX_GIT_COMMIT \"" + git(repo, "rev-parse --short HEAD") + "\"\n")) << header;
  EXPECT_TRUE(contains(header, "#define DEMIX_GIT_MODIFIED 1\n")) << header;

  // Staged but not committed is still modified; committed is clean again, with the new commit.
  git(repo, "add a.txt");
  EXPECT_TRUE(contains(run_script(repo), "#define DEMIX_GIT_MODIFIED 1\n"));
  git(repo, "commit -q -m second");
  header = run_script(repo);
  EXPECT_TRUE(contains(header, "#define DEMIX_GIT_MODIFIED 0\n")) << header;
  EXPECT_TRUE(contains(header, "#define DEMIX_GIT_COMMIT \"" + git(repo, "rev-parse --short HEAD") + "\"\n")) << header;
}

TEST_F(GitVersionScript, RewritesTheHeaderOnlyWhenItChanges) {
  const fs::path repo = make_repo();
  run_script(repo);
  // An old time stamp, so that a rewrite shows whatever the file system's resolution.
  const auto old = fs::last_write_time(header_) - std::chrono::hours(1);
  fs::last_write_time(header_, old);
  run_script(repo);
  EXPECT_EQ(fs::last_write_time(header_), old) << "rewritten although nothing changed: the build would redo it";
  std::ofstream(repo / "a.txt") << "two\n";
  run_script(repo);
  EXPECT_NE(fs::last_write_time(header_), old) << "not rewritten although the tree became modified";
}

TEST_F(GitVersionScript, OutsideACheckoutOrWithoutGitTheCommitIsUnknown) {
  // A plain folder (an unpacked tarball), a folder inside someone else's repository, no git.
  const fs::path plain = root_ / "plain";
  fs::create_directories(plain);
  std::string header = run_script(plain);
  EXPECT_TRUE(contains(header, "#define DEMIX_GIT_COMMIT \"unknown\"\n")) << header;
  EXPECT_TRUE(contains(header, "#define DEMIX_GIT_MODIFIED 0\n")) << header;

  const fs::path repo = make_repo();
  fs::create_directories(repo / "unpacked");
  header = run_script(repo / "unpacked");
  EXPECT_TRUE(contains(header, "#define DEMIX_GIT_COMMIT \"unknown\"\n")) << header;

  header = run_script(repo, "-DGIT_EXECUTABLE=" + shell_quote(root_ / "no-such-git"));
  EXPECT_TRUE(contains(header, "#define DEMIX_GIT_COMMIT \"unknown\"\n")) << header;
}

TEST(Version, CitationFileNamesTheVersionOfCMakeLists) {
  // CITATION.cff repeats PROJECT_VERSION (YAML cannot read CMake): a release that changes one
  // must change the other.
  std::ifstream in(fs::path(DEMIX_SOURCE_DIR) / "CITATION.cff");
  ASSERT_TRUE(in) << "no CITATION.cff in " << DEMIX_SOURCE_DIR;
  std::string line;
  std::string version;
  while (std::getline(in, line)) {
    if (line.rfind("version: ", 0) == 0) version = trimmed(line.substr(9));
  }
  EXPECT_EQ(version, DEMIX_EXPECTED_VERSION) << "the top-level version: of CITATION.cff";
}
