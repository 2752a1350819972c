#include "analyze_input.hpp"

#include <fmt/format.h>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "demix/analysis/bins.hpp"
#include "demix/analysis/readers.hpp"
#include "demix/core/error.hpp"
#include "demix/io/phases.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"

namespace demix::app {

namespace fs = std::filesystem;

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::size_t b = 0;
  while (b <= s.size()) {
    std::size_t e = s.find(',', b);
    if (e == std::string::npos) e = s.size();
    out.push_back(s.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

int parse_int(const std::string& s, const char* opt) {
  try {
    std::size_t pos = 0;
    const int v = std::stoi(s, &pos);
    if (pos == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError(fmt::format("{} '{}': not an integer", opt, s));
}

namespace {

/// The box of a run of ours: the scenario's domain, from config.toml beside its snapshots.h5.
analysis::Box box_from_run_dir(const std::string& snapshots, std::vector<double>* annulus) {
  analysis::Box b;
  const fs::path cfg = fs::path(snapshots).parent_path() / "config.toml";
  if (!fs::exists(cfg)) return b;
  RunConfig c = load_run_config(cfg.string());
  const auto* circular = std::get_if<CircularSplitBottomSpec>(&c.scenario);
  if (annulus && annulus->empty() && circular) *annulus = {circular->r_inner, circular->r_outer};
  // The geometry only: no particles placed (the split-bottom fills would be slow).
  c.without_particles();
  System sys;
  EngineOptions opt;
  build_system(c, sys, opt);
  b.known = true;
  b.lo = sys.domain.lo;
  b.hi = sys.domain.hi;
  b.periodic = sys.domain.periodic;
  b.sector_angle = sys.domain.sector_angle;
  return b;
}

/// Without --from, a run of ours is analysed from the start of its shear on (phases.json beside
/// its snapshots.h5), so that the pour and settling of a split-bottom fill stay out of the
/// averages; says so on stderr. Runs without the record (older runs) keep every frame.
void default_window_to_shear(AnalysisInput& in) {
  if (!(std::isinf(in.from) && in.from < 0)) return;  // an explicit --from
  const fs::path dir = fs::path(in.input).parent_path();
  const std::optional<RunPhases> p = read_phases(dir.empty() ? "." : dir.string());
  if (!p) return;
  if (!p->shear) {
    std::cerr << fmt::format("demix analyze: the run has not started shearing yet ({}: {}); analysing every frame\n",
                             (dir / "phases.json").string(), p->phase);
    return;
  }
  in.from = p->shear->time;
  if (!(in.to >= in.from)) {
    throw InputError(
        fmt::format("--to {}: before the shear start t = {} s of the run ({}); give --from to analyse "
                    "the fill",
                    in.to, in.from, (dir / "phases.json").string()));
  }
  std::cerr << fmt::format(
      "demix analyze: frames from the shear start t = {:.9g} s (step {}) on, from {}; --from "
      "overrides\n",
      in.from, p->shear->step, (dir / "phases.json").string());
}

}  // namespace

std::string resolve_input_format(AnalysisInput& in) {
  if (fs::is_directory(in.input)) {
    const fs::path h5 = fs::path(in.input) / "snapshots.h5";
    if (!fs::exists(h5)) {
      throw InputError(
          fmt::format("'{}' is a directory without snapshots.h5; give a run directory, a "
                      "snapshots.h5 or a LAMMPS/LIGGGHTS dump file",
                      in.input));
    }
    in.input = h5.string();
  }
  std::string format = in.format;
  if (format.empty()) format = fs::path(in.input).extension() == ".h5" ? "ours" : "lammps";
  if (format != "ours" && format != "lammps" && format != "liggghts") {
    throw InputError(
        fmt::format("{}: --format '{}' is not a format; allowed: ours, lammps, liggghts", in.input, format));
  }
  if (format == "ours") {
    if (!in.contacts.empty()) {
      throw InputError(
          fmt::format("{}: --contacts is for LAMMPS/LIGGGHTS dumps; our snapshots hold their contacts", in.input));
    }
    if (!in.type_names.empty() || !in.fixed_types.empty()) {
      throw InputError(
          fmt::format("{}: {} and --fixed-types are for LAMMPS/LIGGGHTS dumps (our files name species and "
                      "mark prescribed particles)",
                      in.input, in.type_names_option));
    }
  }
  return format;
}

analysis::Dataset load_analysis_input(AnalysisInput& in, std::vector<double>* annulus) {
  using namespace analysis;
  const std::string format = resolve_input_format(in);
  if (!(in.to >= in.from)) throw InputError(fmt::format("--from {} --to {}: empty time window", in.from, in.to));
  if (in.dt < 0) throw InputError(fmt::format("--dt {}: must be >= 0", in.dt));
  if (format == "ours") default_window_to_shear(in);
  Dataset d;
  if (format == "ours") {
    d = read_snapshots(in.input);
    if (in.box.empty()) d.box = box_from_run_dir(in.input, annulus);
  } else {
    DumpOptions dopt;
    dopt.dt = in.dt;
    dopt.liggghts = format == "liggghts";
    dopt.require_velocity = in.require_velocity;
    for (const std::string& item : split_list(in.type_names)) {
      const std::size_t eq = item.find('=');
      if (eq == std::string::npos) {
        throw InputError(fmt::format("{} '{}': expected TYPE=NAME", in.type_names_option, item));
      }
      const std::string name = item.substr(eq + 1);
      if (name.empty() || name.find_first_of(", \t") != std::string::npos) {
        throw InputError(
            fmt::format("{} '{}': the name must be non-empty, without spaces or commas", in.type_names_option, item));
      }
      dopt.type_names[parse_int(item.substr(0, eq), in.type_names_option)] = name;
    }
    for (const std::string& t : split_list(in.fixed_types)) dopt.fixed_types.push_back(parse_int(t, "--fixed-types"));
    d = read_lammps_dump(in.input, dopt);
    if (!in.contacts.empty()) {
      const ContactColumns cols =
          in.contact_columns.empty() ? ContactColumns{} : parse_contact_columns(in.contact_columns);
      read_lammps_contacts(in.contacts, cols, d);
    }
  }
  if (!in.box.empty()) {
    if (in.box.size() != 6) throw InputError("--box: needs six numbers XLO XHI YLO YHI ZLO ZHI");
    d.box.known = true;
    for (int k = 0; k < 3; ++k) {
      d.box.lo[k] = in.box[static_cast<std::size_t>(2 * k)];
      d.box.hi[k] = in.box[static_cast<std::size_t>(2 * k + 1)];
      if (!(d.box.hi[k] > d.box.lo[k])) {
        throw InputError(fmt::format("--box: {}HI must be > {}LO", "XYZ"[k], "XYZ"[k]));
      }
    }
  }
  if (!in.periodic.empty()) {
    d.box.periodic = {false, false, false};
    for (const std::string& a : split_list(in.periodic)) {
      d.box.periodic[static_cast<std::size_t>(parse_name(analysis::kCartesianAxisNames, "--periodic", a))] = true;
    }
  }
  return d;
}

}  // namespace demix::app
