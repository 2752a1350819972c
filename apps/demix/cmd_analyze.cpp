// `demix analyze INPUT …`: bin profiles of a run (ours, LAMMPS or LIGGGHTS) — fields
// [3.16]–[3.22], coordination number, contact and kinetic stresses [6.23]–[6.25] (docs/analysis.md).
#include <fmt/format.h>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <numbers>

#include "analyze_input.hpp"
#include "commands.hpp"
#include "demix/analysis/profiles.hpp"
#include "demix/analysis/readers.hpp"
#include "demix/core/error.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"
#include "profile_request.hpp"

namespace demix::app {

namespace {

struct AnalyzeOptions : AnalysisInput {
  ProfileRequest request;
  std::string out;
  bool quiet = false;
  AnalyzeOptions() { type_names_option = "--species"; }
};

int run_analyze(const AnalyzeOptions& given) {
  AnalyzeOptions o = given;
  // Required unless a subcommand (clusters, index, erf, kinetic) was given, so checked here.
  if (o.input.empty()) {
    throw InputError(
        "analyze: INPUT is required (a run directory, its snapshots.h5, or a LAMMPS/LIGGGHTS dump), "
        "or a subcommand: clusters, index, erf, kinetic, regions, profile-fit");
  }
  if (o.out.empty()) throw InputError("analyze: --out FILE is required (the profiles CSV to write)");
  check_profile_request(o.request);
  const analysis::Dataset d = load_analysis_input(o, &o.request.annulus);
  o.request.from = o.from;  // the run's shear start when --from was not given
  o.request.to = o.to;
  const ProfileResult r = compute_profile_request(d, o.request, std::cerr);
  analysis::write_csv(r.table, o.out);
  if (!o.quiet) std::cerr << fmt::format("demix analyze: {} → {}\n", r.summary(), o.out);
  return 0;
}

}  // namespace

void add_analyze_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd =
      app.add_subcommand("analyze", "Bin profiles (fields, stresses, Z) of a run: ours, LAMMPS or LIGGGHTS");
  cmd->add_option("input", o->input,
                  "a run directory or its snapshots.h5, or a LAMMPS/LIGGGHTS 'dump custom' text file");
  cmd->add_option("--format", o->format, "ours | lammps | liggghts (default: ours for .h5, else lammps)")
      ->check(CLI::IsMember({"ours", "lammps", "liggghts"}));
  cmd->add_option("--axis", o->request.axis, "x | y | z (slabs) or r (cylindrical shells about z); default y");
  cmd->add_option("--grid", o->request.grid,
                  "A1,A2: 2-D cells, e.g. r,z or y,z (A1 binned by --bins/--range, A2 by --bins2/--range2)");
  cmd->add_option("--bins2", o->request.bins2, "--grid: number of bins of the second axis");
  cmd->add_option("--range2", o->request.range2, "--grid: LO HI of the second axis, m")->expected(2);
  cmd->add_option("--z-range", o->request.z_range,
                  "LO HI: count only the parts of the particles with LO < z < HI (axis r, x, y)")
      ->expected(2);
  cmd->add_option("--annulus", o->request.annulus,
                  "RI RO of a sector run's annulus, for --axis z (default: from config.toml)")
      ->expected(2);
  cmd->add_option("--bins", o->request.bins, "number of bins");
  cmd->add_option("--range", o->request.range, "LO HI of the binned coordinate, m")->expected(2);
  cmd->add_option(
      "--from", o->from,
      "time window start, s (default: a run of ours from its shear start, phases.json; LAMMPS: step × --dt)");
  cmd->add_option("--to", o->to, "time window end, s");
  cmd->add_option("--window", o->request.window,
                  "DT: space-time map, consecutive windows of DT s over [from, to] (default: the data's span); "
                  "one row per (window, bin), leading column t = window centre");
  cmd->add_option("--out", o->out, "profiles CSV to write");
  cmd->add_option("--contacts", o->contacts, "LAMMPS/LIGGGHTS local contact dump of the same steps (SPEC §3.2a)");
  cmd->add_option("--contact-columns", o->contact_columns,
                  "column map of the contact dump, e.g. id_i=1,id_j=2,fn=3,ft=6,dx=9 (the default)");
  cmd->add_option("--stress", o->request.stress,
                  "branch (spread along the branch vector, default) | point (contact point) | kernel (Gaussian)");
  cmd->add_option("--kernel-width", o->request.kernel_width,
                  "--stress kernel: standard deviation W of the Gaussian, m");
  cmd->add_option("--flow", o->request.flow,
                  "x | y | z | theta: streamwise direction (theta: about the r axis, with --axis r); adds shear_rate, "
                  "pressure, tau, mu, I, d_mean");
  cmd->add_flag("--check-balance", o->request.check_balance,
                "adds the momentum balance along the axis a: dsigma_<a>b_d<a> of sigma_c + sigma_k and each term "
                "(contact, kinetic, mean-flow, species and correlation fluxes, body force, time derivative, "
                "residual) for b = x, y, z");
  cmd->add_option("--gravity", o->request.gravity,
                  "GX GY GZ, m/s2: gravity for the balance's body force (default 0 0 0)")
      ->expected(3);
  cmd->add_option("--density", o->request.density, "particle material density for the kinetic stress, kg/m3 (2520)");
  cmd->add_flag("--include-fixed", o->request.include_fixed, "average prescribed (rough-wall, frozen) particles too");
  cmd->add_option("--species", o->type_names, "LAMMPS: names of atom types, e.g. 1=small,2=large");
  cmd->add_option("--fixed-types", o->fixed_types, "LAMMPS: atom types that are prescribed (frozen), e.g. 3");
  cmd->add_option("--dt", o->dt, "LAMMPS: seconds per timestep, so that --from/--to are times");
  cmd->add_option("--box", o->box, "XLO XHI YLO YHI ZLO ZHI (default: the dump's box, or config.toml of our run)")
      ->expected(6);
  cmd->add_option("--periodic", o->periodic, "periodic axes, e.g. x,z (default: from the dump or config.toml)");
  cmd->add_option("--center", o->request.center, "CX CY of the r axis (default 0 0)")->expected(2);
  cmd->add_flag("--quiet", o->quiet, "no summary line");
  add_analyze_derived_commands(*cmd, action);
  // A subcommand's callback runs first and sets the action; the profiles then do not run.
  cmd->callback([o, &action, cmd] {
    if (cmd->get_subcommands().empty()) action = [o] { return run_analyze(*o); };
  });
}

}  // namespace demix::app
