// `demix run CONFIG --out DIR`: one simulation described by a TOML file.
#include "commands.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"

namespace demix::app {

namespace {
struct RunCommandOptions {
  std::string config, out;
  bool quiet = false;
};
}  // namespace

void add_run_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<RunCommandOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run the simulation described by a TOML file");
  cmd->add_option("config", o->config, "Run file (docs/input.md)")->required();
  cmd->add_option("--out", o->out, "Run directory to create")->required();
  cmd->add_flag("--quiet", o->quiet, "No progress line");
  cmd->callback([o, &action] {
    action = [o] {
      const RunConfig c = load_run_config(o->config);
      RunOptions ro;
      ro.out_dir = o->out;
      ro.quiet = o->quiet;
      return execute_run(c, ro);
    };
  });
}

}  // namespace demix::app
