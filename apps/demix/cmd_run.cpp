// `demix run CONFIG --out DIR`: one simulation described by a TOML file;
// `demix resume DIR`: continue it from its newest valid checkpoint.
#include "commands.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"

namespace demix::app {

namespace {
struct RunCommandOptions {
  std::string config, out;
  bool quiet = false, report = false;
  long long stop_at_step = -1;
  double duration = 0.0;
};

void add_common(CLI::App* cmd, RunCommandOptions& o) {
  cmd->add_flag("--quiet", o.quiet, "No progress line");
  cmd->add_option("--stop-at-step", o.stop_at_step,
                  "Checkpoint and stop (exit code 75) when the step counter reaches this; continue with demix resume");
}
}  // namespace

void add_run_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<RunCommandOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run the simulation described by a TOML file");
  cmd->add_option("config", o->config, "Run file (docs/input.md)")->required();
  cmd->add_option("--out", o->out, "Run directory to create")->required();
  add_common(cmd, *o);
  cmd->add_flag("--report", o->report, "At the end of the run, write its report to DIR/report (demix report)");
  cmd->callback([o, &action] {
    action = [o] {
      const RunConfig c = load_run_config(o->config);
      RunOptions ro;
      ro.out_dir = o->out;
      ro.quiet = o->quiet;
      ro.stop_at_step = o->stop_at_step;
      const int code = execute_run(c, ro);
      return code == 0 && o->report ? write_report(o->out, "", o->quiet) : code;
    };
  });

  auto r = std::make_shared<RunCommandOptions>();
  CLI::App* res = app.add_subcommand(
      "resume", "Continue a run (stopped, killed or finished) from its newest valid checkpoint, bit for bit");
  res->add_option("dir", r->out, "Run directory made by demix run")->required();
  res->add_option("--duration", r->duration, "New duration of the run, s (extends a finished run)")
      ->check(CLI::PositiveNumber);
  add_common(res, *r);
  res->add_flag("--report", r->report, "At the end of the run, write its report to DIR/report (demix report)");
  res->callback([r, &action] {
    action = [r] {
      RunOptions ro;
      ro.out_dir = r->out;
      ro.quiet = r->quiet;
      ro.stop_at_step = r->stop_at_step;
      const int code = resume_run(ro, r->duration);
      return code == 0 && r->report ? write_report(r->out, "", r->quiet) : code;
    };
  });
}

}  // namespace demix::app
