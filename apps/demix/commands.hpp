#pragma once
// Each subcommand of `demix` registers itself on the CLI11 app; main() dispatches and turns
// InputError into exit code 2.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace demix::app {

/// A subcommand's action, run after parsing.
using Action = std::function<int()>;

/// Registers every subcommand (and --version) on `app` (cli.cpp).
void add_all_commands(CLI::App& app, Action& action);

void add_params_command(CLI::App& app, Action& action);
void add_collide_command(CLI::App& app, Action& action);
void add_image_command(CLI::App& app, Action& action);
/// `image render|field|flow|overlay` under the `image` command (cmd_image_views.cpp).
void add_image_view_commands(CLI::App* image, Action& action);
void add_bench_command(CLI::App& app, Action& action);
void add_run_command(CLI::App& app, Action& action);
void add_continuum_command(CLI::App& app, Action& action);
void add_analyze_command(CLI::App& app, Action& action);
void add_report_command(CLI::App& app, Action& action);
/// Runs the report of a run directory (cmd_report.cpp); returns its exit code.
int write_report(const std::string& run_dir, const std::string& out, bool quiet);
/// `analyze clusters|index|erf|kinetic`: derived results (SPEC §3.3–3.4), registered on `analyze`.
void add_analyze_derived_commands(CLI::App& analyze, Action& action);

}  // namespace demix::app
