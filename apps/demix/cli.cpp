// The `demix` command line as a library: every subcommand registered on one CLI11 app. The
// executable (main.cpp) and the Python module (python/, `demix.command`) both run it.
#include "commands.hpp"
#include "demix/core/build_info.hpp"

namespace demix::app {

void add_all_commands(CLI::App& app, Action& action) {
  app.require_subcommand(1);
  // The version, commit, compiler and options of this build (demix::build_info()).
  app.set_version_flag("--version", [] { return build_info_text(); });
  add_params_command(app, action);
  add_collide_command(app, action);
  add_image_command(app, action);
  add_run_command(app, action);
  add_bench_command(app, action);
  add_continuum_command(app, action);
  add_analyze_command(app, action);
  add_report_command(app, action);
}

}  // namespace demix::app
