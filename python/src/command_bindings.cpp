// demix.command(["continuum", "solve", ...]): any `demix` command line run in this process, with
// the command's own parsing, checks and files. Bad input raises InputError with the message the
// command prints; the return value is the command's exit code (0, or e.g. 75 for a run stopped at
// --stop-at-step). The continuum and image wrappers of the package are built on it.
#include <CLI/CLI.hpp>

#include "convert.hpp"

#include "bindings.hpp"
#include "commands.hpp"
#include "demix/core/error.hpp"

namespace demix::python {

namespace {

int run_command(const std::vector<std::string>& args) {
  CLI::App app{"demix"};
  app::Action action;
  app::add_all_commands(app, action);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses a reversed vector
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    py::print(app.help());
    return 0;
  } catch (const CLI::ParseError& e) {
    throw InputError(e.what());
  }
  return action ? action() : 0;
}

}  // namespace

void bind_commands(py::module_& m) {
  m.def("command", &run_command, py::arg("args"),
        "Runs a demix command line (without the leading 'demix') in this process; returns its exit code");
}

}  // namespace demix::python
