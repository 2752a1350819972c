// `demix analyze clusters|index|erf|kinetic INPUT …`: derived results of a run (SPEC §3.3–3.4,
// docs/analysis.md): contact clusters, the segregation index σ̄(t) and its fits, the shear-band
// erf fit [2.1] with the prediction [2.2], and the kinetic-theory segregation velocity
// [4.1]–[4.14] beside the measured one. The options are declared here; the checks, the numbers
// and the files are the library's (demix/analysis/derived_commands.hpp).
#include <iostream>
#include <memory>

#include "analyze_input.hpp"
#include "commands.hpp"
#include "demix/analysis/derived_commands.hpp"
#include "demix/analysis/profile_fits.hpp"
#include "demix/core/error.hpp"

namespace demix::app {

namespace {

/// What every derived subcommand reads (the input and how to interpret it) and writes.
struct InputOptions : AnalysisInput {
  std::string out;
  bool include_fixed = false, quiet = false;
};

/// Reads the input as `demix analyze` does (ours, LAMMPS or LIGGGHTS, with contacts).
analysis::Dataset load_input(InputOptions& o) {
  if (o.input.empty())
    throw InputError("INPUT is required: a run directory, its snapshots.h5, or a LAMMPS/LIGGGHTS dump");
  if (o.out.empty()) throw InputError("--out FILE is required");
  return load_analysis_input(o);
}

/// The output and window of the derived analyses (after load_input: a run's window may start at
/// its shear start).
analysis::DerivedOutput output_of(const InputOptions& o) { return {o.out, o.include_fixed, o.from, o.to}; }

void add_input_options(CLI::App* cmd, InputOptions& o) {
  cmd->add_option("input", o.input, "a run directory or its snapshots.h5, or a LAMMPS/LIGGGHTS 'dump custom' file");
  cmd->add_option("--out", o.out, "CSV to write");
  cmd->add_option("--format", o.format, "ours | lammps | liggghts (default: ours for .h5, else lammps)")
      ->check(CLI::IsMember({"ours", "lammps", "liggghts"}));
  cmd->add_option(
      "--from", o.from,
      "time window start, s (default: a run of ours from its shear start, phases.json; LAMMPS: step × --dt)");
  cmd->add_option("--to", o.to, "time window end, s");
  cmd->add_option("--contacts", o.contacts, "LAMMPS/LIGGGHTS local contact dump of the same steps (SPEC §3.2a)");
  cmd->add_option("--contact-columns", o.contact_columns, "column map of the contact dump (see demix analyze)");
  cmd->add_option("--type-names", o.type_names, "LAMMPS: names of atom types, e.g. 1=small,2=large");
  cmd->add_option("--fixed-types", o.fixed_types, "LAMMPS: atom types that are prescribed (frozen), e.g. 3");
  cmd->add_option("--dt", o.dt, "LAMMPS: seconds per timestep, so that times are in s");
  cmd->add_option("--box", o.box, "XLO XHI YLO YHI ZLO ZHI (default: the dump's box, or config.toml of our run)")
      ->expected(6);
  cmd->add_option("--periodic", o.periodic, "periodic axes, e.g. x,z (default: from the dump or config.toml)");
  cmd->add_flag("--include-fixed", o.include_fixed, "count prescribed (rough-wall, frozen) particles too");
  cmd->add_flag("--quiet", o.quiet, "no summary line");
}

void summary(const InputOptions& o, const std::string& text) {
  if (!o.quiet) std::cerr << "demix analyze " << text << '\n';
}

/// Checks the options (`check`), reads the input, runs `command` and prints its summary line.
template <class Args, class Check, class Command>
int run_derived(InputOptions& in, const Args& a, Check check, Command command) {
  check(a);
  const analysis::Dataset d = load_input(in);
  summary(in, command(d, output_of(in), a));
  return 0;
}

struct ClustersOptions {
  InputOptions in;
  analysis::ClustersArgs a;
};
struct IndexCmdOptions {
  InputOptions in;
  analysis::IndexArgs a;
};
struct RegionsOptions {
  InputOptions in;
  analysis::RegionsArgs a;
};
struct ErfOptions {
  InputOptions in;
  analysis::ErfArgs a;
};
struct KineticOptions {
  InputOptions in;
  analysis::KineticArgs a;
};

}  // namespace

void add_analyze_derived_commands(CLI::App& analyze, Action& action) {
  {
    auto o = std::make_shared<ClustersOptions>();
    CLI::App* c =
        analyze.add_subcommand("clusters", "Contact clusters per frame: N_c/N distribution, N_cm/N (SPEC §3.3)");
    add_input_options(c, o->in);
    c->add_option("--sizes", o->a.sizes, "also write the cluster-size distribution CSV here");
    c->callback([o, &action] {
      action = [o] {
        return run_derived(
            o->in, o->a, [](const auto&) {}, analysis::clusters_command);
      };
    });
  }
  {
    auto o = std::make_shared<IndexCmdOptions>();
    CLI::App* c = analyze.add_subcommand("index", "Segregation index sigma(t) and its fits (SPEC §3.3)");
    add_input_options(c, o->in);
    c->add_option("--axis", o->a.axis, "x | y | z (slabs) or r (shells about --center), default y");
    c->add_option("--bins", o->a.bins, "number of bins N_y");
    c->add_option("--range", o->a.range, "LO HI of the binned coordinate, m")->expected(2);
    c->add_option("--center", o->a.center, "CX CY of the r axis (default 0 0)")->expected(2);
    c->add_option("--species", o->a.species, "the species whose concentration phi is indexed");
    c->add_option("--fit", o->a.fit, "one | two: fit the one- or two-stage form");
    c->add_option("--t0", o->a.t0, "time origin of the fit, s (default 0)");
    c->add_option("--json", o->a.json, "write the fit (values, errors, covariance) as JSON here");
    c->callback([o, &action] {
      action = [o] { return run_derived(o->in, o->a, analysis::check_index_args, analysis::index_command); };
    });
  }
  {
    auto o = std::make_shared<ErfOptions>();
    CLI::App* c = analyze.add_subcommand("erf", "Shear band: omega(r, z), erf fit [2.1] per height, prediction [2.2]");
    add_input_options(c, o->in);
    c->add_option("--center", o->a.center, "CX CY of the rotation axis (default 0 0)")->expected(2);
    c->add_option("--r-bins", o->a.r_bins, "number of shells in r");
    c->add_option("--r-range", o->a.r_range, "LO HI of r, m")->expected(2);
    c->add_option("--z-bins", o->a.z_bins, "number of slices in z");
    c->add_option("--z-range", o->a.z_range, "LO HI of z, m")->expected(2);
    c->add_option("--omega", o->a.omega, "rotation rate of the inner part Omega, rad/s");
    c->add_option("--fill-height", o->a.fill_height, "fill height H for the prediction [2.2], m");
    c->add_option("--split", o->a.split, "split radius R_s for the prediction [2.2], m");
    c->add_option("--base", o->a.base, "z of the base (z = 0 of [2.2]), m (default 0)");
    c->add_option("--grid", o->a.grid, "also write the omega(r, z) grid CSV here");
    c->add_option("--json", o->a.json, "also write the fits (values, errors, converged, reason, raw) as JSON here");
    c->callback([o, &action] {
      action = [o] { return run_derived(o->in, o->a, analysis::check_erf_args, analysis::erf_command); };
    });
  }
  {
    auto o = std::make_shared<KineticOptions>();
    CLI::App* c = analyze.add_subcommand("kinetic", "Kinetic-theory v_s - v_l [4.1]-[4.14] beside the measured one");
    add_input_options(c, o->in);
    c->add_option("--axis", o->a.axis, "x | y | z: the segregation direction (slabs), default y");
    c->add_option("--bins", o->a.bins, "number of bins");
    c->add_option("--range", o->a.range, "LO HI of the binned coordinate, m")->expected(2);
    c->add_option("--small", o->a.small, "the small species (default: the one of smaller mean radius)");
    c->add_option("--large", o->a.large, "the large species");
    c->add_option("--radii", o->a.radii, "R_SMALL R_LARGE, m (default: the species' mean radii)")->expected(2);
    c->add_option("--density", o->a.density, "particle material density, kg/m3 (2520)");
    c->add_option("--restitution", o->a.restitution, "restitution coefficient e of [4.3] (0.9)");
    c->add_option("--pressure", o->a.pressure, "mixture (default) | literal: temperature in [4.2] (docs/analysis.md)");
    c->add_option("--z-range", o->a.z_range,
                  "LO HI: only the height layer LO < z < HI, m (the parallel cell's bulk or surface layer)")
        ->expected(2);
    c->callback([o, &action] {
      action = [o] { return run_derived(o->in, o->a, analysis::check_kinetic_args, analysis::kinetic_command); };
    });
  }
  {
    auto o = std::make_shared<RegionsOptions>();
    CLI::App* c = analyze.add_subcommand(
        "regions", "Solids fraction, concentration and relative flux of each species in named regions over time");
    add_input_options(c, o->in);
    c->add_option("--axis", o->a.axis, "x | y | z (slabs) or r (shells about --center), default y");
    c->add_option("--center", o->a.center, "CX CY of the r axis (default 0 0)")->expected(2);
    c->add_option("--z-range", o->a.z_range, "LO HI: only the height layer LO < z < HI, m")->expected(2);
    c->add_option("--region", o->a.regions, "NAME=LO,HI: a region LO < s < HI of the axis, m (repeat for several)");
    c->add_option("--difference", o->a.differences, "A-B: also region A minus region B (repeatable)");
    c->add_option("--window", o->a.window, "time window, s (default: one window over the whole span)");
    c->callback([o, &action] {
      action = [o] { return run_derived(o->in, o->a, analysis::check_regions_args, analysis::regions_command); };
    });
  }
  {
    struct ProfileFitOptions {
      analysis::ProfileFitArgs a;
      bool quiet = false;
    };
    auto o = std::make_shared<ProfileFitOptions>();
    CLI::App* c = analyze.add_subcommand(
        "profile-fit",
        "Fit a column of a profile CSV: exp, offset_exp, proportional, wall_layering (Figs 6.5, 6.10, 7.1)");
    c->add_option("csv", o->a.input, "a profile table written by demix analyze");
    c->add_option("--x", o->a.x, "the abscissa column (default bin_center)");
    c->add_option("--y", o->a.y, "the column fitted, e.g. sigma_k_yy");
    c->add_option("--minus", o->a.minus, "fit y minus this column, e.g. --y R_c_3mm --minus R_k_3mm");
    c->add_option("--model", o->a.model,
                  "exp: A exp(B|x-x0|) | offset_exp: C - A exp(B|x-x0|) | proportional: B x | wall_layering "
                  "(docs/analysis.md)");
    c->add_option("--center", o->a.center, "x0 of exp and offset_exp; the wall's x of wall_layering (default 0)");
    c->add_option("--period", o->a.period, "wall_layering: the expected layer spacing (about a diameter), m");
    c->add_option("--range", o->a.range, "LO HI: fit only the rows with LO <= x <= HI")->expected(2);
    c->add_option("--out", o->a.out, "the fit JSON to write");
    c->add_option("--curve", o->a.curve, "also write x, y, y_fit, residual as CSV here");
    c->add_flag("--quiet", o->quiet, "no summary line");
    c->callback([o, &action] {
      action = [o] {
        const std::string line = analysis::profile_fit_command(o->a);
        if (!o->quiet) std::cerr << "demix analyze " << line << '\n';
        return 0;
      };
    });
  }
}

}  // namespace demix::app
