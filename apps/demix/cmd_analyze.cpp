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
#include "demix/analysis/bins_option.hpp"
#include "demix/analysis/profiles.hpp"
#include "demix/analysis/readers.hpp"
#include "demix/core/error.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"

namespace demix::app {

namespace {

struct AnalyzeOptions : AnalysisInput {
  std::string axis, grid, flow, out, stress = "branch";
  int bins = 0;
  std::vector<double> range, center{0.0, 0.0}, z_range, range2, annulus;
  int bins2 = 0;
  double kernel_width = 0.0;
  bool check_balance = false;
  std::vector<double> gravity;
  double density = 2520.0, window = 0.0;
  bool include_fixed = false, quiet = false;
  AnalyzeOptions() { type_names_option = "--species"; }
};

int run_analyze(const AnalyzeOptions& given) {
  using namespace analysis;
  AnalyzeOptions o = given;
  // Required unless a subcommand (clusters, index, erf, kinetic) was given, so checked here.
  if (o.input.empty()) {
    throw InputError(
        "analyze: INPUT is required (a run directory, its snapshots.h5, or a LAMMPS/LIGGGHTS dump), "
        "or a subcommand: clusters, index, erf, kinetic, regions, profile-fit");
  }
  if (o.out.empty()) throw InputError("analyze: --out FILE is required (the profiles CSV to write)");
  if (o.range.empty()) throw InputError("analyze: --range LO HI is required");
  if (o.bins < 1) throw InputError(fmt::format("--bins {}: must be >= 1 (--bins N is required)", o.bins));
  if (o.range.size() != 2 || !(o.range[1] > o.range[0]))
    throw InputError("--range LO HI: needs two numbers with LO < HI");
  if (!(o.density > 0)) throw InputError(fmt::format("--density {}: must be > 0", o.density));
  Dataset d = load_analysis_input(o, &o.annulus);
  ProfileOptions po;
  Bins& b = po.bins;
  auto axis_of = [](const std::string& a, const char* opt) { return parse_name(kAxisNames, opt, a); };
  // --grid A1,A2: 2-D cells, the first axis with --bins/--range, the second with --bins2/--range2.
  std::string axis = o.axis.empty() ? "y" : o.axis;
  Axis axis2 = Axis::z;
  const bool grid = !o.grid.empty();
  if (grid) {
    const std::vector<std::string> g = split_list(o.grid);
    if (g.size() != 2) throw InputError(fmt::format("--grid '{}': expected two axes A1,A2, e.g. r,z or y,z", o.grid));
    if (!o.axis.empty() && o.axis != g[0])
      throw InputError(
          fmt::format("--axis {} and --grid {}: the grid's first axis is the binned axis", o.axis, o.grid));
    axis = g[0];
    axis2 = axis_of(g[1], "--grid");
    if (axis2 == Axis::r) throw InputError(fmt::format("--grid '{}': r can only be the first axis (r,z)", o.grid));
    if (g[0] == g[1]) throw InputError(fmt::format("--grid '{}': the two axes must differ", o.grid));
    if (g[0] == "r" && axis2 != Axis::z)
      throw InputError(fmt::format("--grid '{}': shells (r) pair with z only", o.grid));
    if (o.bins2 < 1)
      throw InputError(fmt::format("--grid: --bins2 {}: must be >= 1 (the second axis's bins)", o.bins2));
    if (o.range2.size() != 2 || !(o.range2[1] > o.range2[0]))
      throw InputError("--grid: --range2 LO HI: needs two numbers with LO < HI (the second axis's range)");
    if (!o.z_range.empty()) throw InputError("--z-range is for 1-D bins; with --grid use --range2");
  } else if (o.bins2 != 0 || !o.range2.empty()) {
    throw InputError("--bins2/--range2 need --grid A1,A2");
  }
  b.axis = axis_of(axis, "--axis");
  b.n = o.bins;
  b.lo = o.range[0];
  b.hi = o.range[1];
  if (!d.box.known)
    throw InputError(fmt::format(
        "{}: the box is not known (no config.toml beside it): give --box XLO XHI YLO YHI ZLO ZHI", o.input));
  const bool sector = d.box.sector_angle > 0.0;
  // The second axis (a grid's, or the z slab of --z-range).
  if (!o.z_range.empty()) {
    restrict_to_layer(b, d, o.z_range);
  } else if (grid) {
    b.n2 = o.bins2;
    b.lo2 = o.range2[0];
    b.hi2 = o.range2[1];
  }
  b.axis2 = b.n2 > 0 ? (grid ? axis2 : Axis::z) : Axis::z;
  if (b.n2 > 0) {
    const int a2 = static_cast<int>(b.axis2);
    if (d.box.periodic[static_cast<std::size_t>(a2)]) {
      b.periodic2 = true;
      b.period2 = d.box.length(a2);
    }
  }
  if (b.axis == Axis::r) {
    if (b.lo < 0) throw InputError("--range: r must be >= 0");
    if (o.center.size() != 2) throw InputError("--center: needs two numbers CX CY");
    b.cx = o.center[0];
    b.cy = o.center[1];
    b.extent = d.box.length(2);
    // A periodic sector holds Θ/2π of every shell (the particles across a face are images).
    if (sector) b.turn_fraction = d.box.sector_angle / (2.0 * std::numbers::pi);
  } else {
    const int a = static_cast<int>(b.axis);
    if (sector && (b.axis != Axis::z || b.n2 > 0)) {
      throw InputError(
          fmt::format("{}: the run is a periodic sector about z; slabs normal to x or y (also in a grid "
                      "or with --z-range) would cut the sector's faces; use --axis r (shells), --axis z "
                      "(levels) or --grid r,z",
                      o.input));
    }
    if (b.n2 > 0) {
      // Slab × slab: V = w1 w2 × the box length along the third axis.
      b.extent = d.box.length(3 - a - static_cast<int>(b.axis2));
    } else if (sector) {
      // A z slab of the sector R_i < r < R_o, 0 ≤ θ < Θ: cross-section Θ/2 (R_o² − R_i²).
      if (o.annulus.size() != 2 || !(o.annulus[1] > o.annulus[0]) || o.annulus[0] < 0)
        throw InputError(
            fmt::format("{}: a sector run binned along z needs the annulus R_i R_o (from config.toml of a "
                        "circular split-bottom run, or --annulus RI RO)",
                        o.input));
      b.extent = 0.5 * d.box.sector_angle * (o.annulus[1] * o.annulus[1] - o.annulus[0] * o.annulus[0]);
    } else {
      b.extent = d.box.length((a + 1) % 3) * d.box.length((a + 2) % 3);
    }
    if (d.box.periodic[static_cast<std::size_t>(a)]) {
      b.periodic = true;
      b.period_lo = d.box.lo[a];
      b.period = d.box.length(a);
    }
  }
  po.t_from = o.from;
  po.t_to = o.to;
  po.include_fixed = o.include_fixed;
  po.density = o.density;
  po.method = parse_name(kStressMethodNames, "--stress", o.stress);
  if (po.method == StressMethod::kernel && !(o.kernel_width > 0.0))
    throw InputError(fmt::format("--stress kernel needs --kernel-width W > 0 (m), got {}", o.kernel_width));
  if (o.kernel_width != 0.0 && po.method != StressMethod::kernel)
    throw InputError("--kernel-width is for --stress kernel");
  po.kernel_width = o.kernel_width;
  if (!o.flow.empty()) po.flow_axis = parse_name(kFlowAxisNames, "--flow", o.flow);
  po.balance = o.check_balance;
  if (!o.gravity.empty()) {
    if (!o.check_balance) throw InputError("--gravity is for --check-balance (the body-force term)");
    po.gravity = {o.gravity[0], o.gravity[1], o.gravity[2]};
  }
  if (o.window != 0.0) {
    // Space–time map: one row per (window, bin), a leading column t (window centre).
    if (!(o.window > 0.0)) throw InputError(fmt::format("--window {}: must be > 0", o.window));
    const Table map = window_map(d, po, o.window, std::cerr);
    write_csv(map, o.out);
    if (!o.quiet) {
      std::cerr << fmt::format("demix analyze: {} windows of {} s with frames, {} bins → {}\n",
                               map.rows.size() / static_cast<std::size_t>(b.count()), o.window, b.count(), o.out);
    }
    return 0;
  }
  const Profiles p = compute_profiles(d, po);
  write_profiles_csv(p, o.out);
  if (!o.quiet) {
    std::cerr << fmt::format("demix analyze: {} frames ({} with contacts), {} species, {} bins → {}\n", p.frames,
                             p.contact_frames, p.species.size(), b.count(), o.out);
  }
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
  cmd->add_option("--axis", o->axis, "x | y | z (slabs) or r (cylindrical shells about z); default y");
  cmd->add_option("--grid", o->grid,
                  "A1,A2: 2-D cells, e.g. r,z or y,z (A1 binned by --bins/--range, A2 by --bins2/--range2)");
  cmd->add_option("--bins2", o->bins2, "--grid: number of bins of the second axis");
  cmd->add_option("--range2", o->range2, "--grid: LO HI of the second axis, m")->expected(2);
  cmd->add_option("--z-range", o->z_range,
                  "LO HI: count only the parts of the particles with LO < z < HI (axis r, x, y)")
      ->expected(2);
  cmd->add_option("--annulus", o->annulus, "RI RO of a sector run's annulus, for --axis z (default: from config.toml)")
      ->expected(2);
  cmd->add_option("--bins", o->bins, "number of bins");
  cmd->add_option("--range", o->range, "LO HI of the binned coordinate, m")->expected(2);
  cmd->add_option(
      "--from", o->from,
      "time window start, s (default: a run of ours from its shear start, phases.json; LAMMPS: step × --dt)");
  cmd->add_option("--to", o->to, "time window end, s");
  cmd->add_option("--window", o->window,
                  "DT: space-time map, consecutive windows of DT s over [from, to] (default: the data's span); "
                  "one row per (window, bin), leading column t = window centre");
  cmd->add_option("--out", o->out, "profiles CSV to write");
  cmd->add_option("--contacts", o->contacts, "LAMMPS/LIGGGHTS local contact dump of the same steps (SPEC §3.2a)");
  cmd->add_option("--contact-columns", o->contact_columns,
                  "column map of the contact dump, e.g. id_i=1,id_j=2,fn=3,ft=6,dx=9 (the default)");
  cmd->add_option("--stress", o->stress,
                  "branch (spread along the branch vector, default) | point (contact point) | kernel (Gaussian)");
  cmd->add_option("--kernel-width", o->kernel_width, "--stress kernel: standard deviation W of the Gaussian, m");
  cmd->add_option("--flow", o->flow,
                  "x | y | z | theta: streamwise direction (theta: about the r axis, with --axis r); adds shear_rate, "
                  "pressure, tau, mu, I, d_mean");
  cmd->add_flag("--check-balance", o->check_balance,
                "adds the momentum balance along the axis a: dsigma_<a>b_d<a> of sigma_c + sigma_k and each term "
                "(contact, kinetic, mean-flow, species and correlation fluxes, body force, time derivative, "
                "residual) for b = x, y, z");
  cmd->add_option("--gravity", o->gravity, "GX GY GZ, m/s2: gravity for the balance's body force (default 0 0 0)")
      ->expected(3);
  cmd->add_option("--density", o->density, "particle material density for the kinetic stress, kg/m3 (2520)");
  cmd->add_flag("--include-fixed", o->include_fixed, "average prescribed (rough-wall, frozen) particles too");
  cmd->add_option("--species", o->type_names, "LAMMPS: names of atom types, e.g. 1=small,2=large");
  cmd->add_option("--fixed-types", o->fixed_types, "LAMMPS: atom types that are prescribed (frozen), e.g. 3");
  cmd->add_option("--dt", o->dt, "LAMMPS: seconds per timestep, so that --from/--to are times");
  cmd->add_option("--box", o->box, "XLO XHI YLO YHI ZLO ZHI (default: the dump's box, or config.toml of our run)")
      ->expected(6);
  cmd->add_option("--periodic", o->periodic, "periodic axes, e.g. x,z (default: from the dump or config.toml)");
  cmd->add_option("--center", o->center, "CX CY of the r axis (default 0 0)")->expected(2);
  cmd->add_flag("--quiet", o->quiet, "no summary line");
  add_analyze_derived_commands(*cmd, action);
  // A subcommand's callback runs first and sets the action; the profiles then do not run.
  cmd->callback([o, &action, cmd] {
    if (cmd->get_subcommands().empty()) action = [o] { return run_analyze(*o); };
  });
}

}  // namespace demix::app
