// demix — simulate and analyse segregation in dense granular mixtures.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "demix/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"demix: soft-sphere DEM and analysis of shear-induced segregation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "demix 0.1.0");
  demix::app::Action action;
  demix::app::add_params_command(app, action);
  demix::app::add_collide_command(app, action);
  demix::app::add_image_command(app, action);
  demix::app::add_run_command(app, action);
  demix::app::add_bench_command(app, action);
  demix::app::add_continuum_command(app, action);
  demix::app::add_analyze_command(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;  // bad command lines are bad input: exit code 2
  }
  try {
    return action ? action() : 0;
  } catch (const demix::InputError& e) {
    std::cerr << "demix: error: " << e.what() << '\n';
    return 2;
  } catch (const demix::SimulationError& e) {
    std::cerr << "demix: simulation failed: " << e.what() << '\n';
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "demix: internal error: " << e.what() << '\n';
    return 1;
  }
}
