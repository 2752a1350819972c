// `demix report RUN_DIR [--out DIR]`: the figures and the offline index.html of a run
// (docs/report.md). The report is the Python package's (python/demix/report.py, which analyses
// through the same library as `demix analyze`); this command runs it with Debian's Python and the
// package of this build, and `demix run --report` runs it at the end of a run.
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "commands.hpp"
#include "demix/core/error.hpp"

extern char** environ;

namespace demix::app {

namespace {

struct ReportOptions {
  std::string run_dir, out;
  bool quiet = false;
};

}  // namespace

int write_report(const std::string& run_dir, const std::string& out, bool quiet) {
#ifndef DEMIX_PYTHON_PACKAGE_DIR
  (void)run_dir;
  (void)out;
  (void)quiet;
  throw InputError("demix report: this build has no Python package (configured with DEMIX_PYTHON=OFF)");
#else
  // The package of this build first; DEMIX_PYTHONPATH (e.g. an installed copy) may replace it.
  const char* override_path = std::getenv("DEMIX_PYTHONPATH");
  std::string path = override_path ? override_path : DEMIX_PYTHON_PACKAGE_DIR;
  if (const char* old = std::getenv("PYTHONPATH"); old && *old) path += std::string(":") + old;
  setenv("PYTHONPATH", path.c_str(), 1);
  std::vector<std::string> args{DEMIX_PYTHON_EXECUTABLE, "-m", "demix.report", run_dir};
  if (!out.empty()) args.insert(args.end(), {"--out", out});
  if (quiet) args.emplace_back("--quiet");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (const int e = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ); e != 0) {
    throw InputError(fmt::format("demix report: cannot start {}: {}", argv[0], std::strerror(e)));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw InputError(fmt::format("demix report: waiting for {}: {}", argv[0], std::strerror(errno)));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
#endif
}

void add_report_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand("report", "Figures (PNG, PDF) and an offline index.html of a run");
  cmd->add_option("run_dir", o->run_dir, "Run directory made by demix run")->required();
  cmd->add_option("--out", o->out, "Folder of the report (default RUN_DIR/report)");
  cmd->add_flag("--quiet", o->quiet, "No progress lines");
  cmd->callback([o, &action] { action = [o] { return write_report(o->run_dir, o->out, o->quiet); }; });
}

}  // namespace demix::app
