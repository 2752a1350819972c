// `analyze regions` (derived_commands.hpp): the solids fraction, concentration and relative flux
// [3.16], [3.20]–[3.22] of every species in named regions of one axis, per time window, and the
// differences between regions — the flux toward the walls or the centre of SPEC §3.3
// (⟨f_i Δv_i⟩_out = ⟨…⟩_{y>0} − ⟨…⟩_{y<0} in the chute; ⟨…⟩_{y<0} − ⟨…⟩_{y>0} in the parallel cell),
// and the inner against the outer part of a slice or the shear zone against the rest.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <map>

#include "demix/analysis/bins_option.hpp"
#include "demix/analysis/derived_commands.hpp"
#include "demix/analysis/profiles.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace demix::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Region {
  std::string name;
  double lo = 0.0, hi = 0.0;
};

/// "NAME=LO,HI" → a region; InputError naming the option otherwise.
Region parse_region(const std::string& text) {
  const auto eq = text.find('=');
  const auto comma = text.find(',', eq == std::string::npos ? 0 : eq);
  Region r;
  bool ok = eq != std::string::npos && eq > 0 && comma != std::string::npos;
  if (ok) {
    r.name = text.substr(0, eq);
    char* end = nullptr;
    const std::string lo = text.substr(eq + 1, comma - eq - 1), hi = text.substr(comma + 1);
    r.lo = std::strtod(lo.c_str(), &end);
    ok = !lo.empty() && *end == '\0';
    r.hi = std::strtod(hi.c_str(), &end);
    ok = ok && !hi.empty() && *end == '\0' && std::isfinite(r.lo) && std::isfinite(r.hi) && r.hi > r.lo;
  }
  if (!ok || r.name.find_first_of(" ,=-") != std::string::npos) {
    throw InputError(
        fmt::format("--region '{}': expected NAME=LO,HI with LO < HI (m) and a NAME without spaces, "
                    "commas, '=' or '-', e.g. walls=0,0.025",
                    text));
  }
  return r;
}

std::vector<Region> parse_regions(const RegionsArgs& a) {
  if (a.regions.empty()) throw InputError("--region NAME=LO,HI is required (at least one region)");
  std::vector<Region> out;
  for (const std::string& t : a.regions) {
    out.push_back(parse_region(t));
    for (std::size_t k = 0; k + 1 < out.size(); ++k) {
      if (out[k].name == out.back().name) throw InputError(fmt::format("--region: '{}' is named twice", out[k].name));
    }
  }
  return out;
}

/// "A-B" → the indices of regions A and B.
std::pair<std::size_t, std::size_t> parse_difference(const std::string& text, const std::vector<Region>& regions) {
  const auto dash = text.find('-');
  auto index = [&](const std::string& name) -> std::size_t {
    for (std::size_t k = 0; k < regions.size(); ++k)
      if (regions[k].name == name) return k;
    std::string known;
    for (const Region& r : regions) known += (known.empty() ? "" : ", ") + r.name;
    throw InputError(fmt::format("--difference '{}': '{}' is not a region; allowed: {}", text, name, known));
  };
  if (dash == std::string::npos || dash == 0 || dash + 1 == text.size())
    throw InputError(fmt::format("--difference '{}': expected A-B with A and B region names", text));
  return {index(text.substr(0, dash)), index(text.substr(dash + 1))};
}

/// The quantities of one region in one window, per species of the data set (NaN: none there).
struct RegionValues {
  double f_mix = kNaN;
  std::vector<double> f, phi, flux;
};

RegionValues region_values(const Profiles& p, const Dataset& d, int component) {
  RegionValues v;
  const std::size_t S = d.species_names.size();
  v.f.assign(S, 0.0);
  v.phi.assign(S, kNaN);
  v.flux.assign(S, kNaN);
  v.f_mix = p.mix.f[0];
  for (const SpeciesProfile& s : p.species) {
    for (std::size_t q = 0; q < S; ++q) {
      if (d.species_names[q] != s.name) continue;
      v.f[q] = s.f[0];
      v.phi[q] = s.phi[0];
      v.flux[q] = s.flux[0][static_cast<std::size_t>(component)];
    }
  }
  return v;
}

}  // namespace

void check_regions_args(const RegionsArgs& a) {
  const std::vector<Region> regions = parse_regions(a);
  for (const std::string& t : a.differences) parse_difference(t, regions);
  if (!(a.window >= 0.0) || !std::isfinite(a.window))
    throw InputError(fmt::format("--window {}: must be > 0 (s), or 0 for one window", a.window));
  if (a.center.size() != 2) throw InputError("--center: needs two numbers CX CY");
}

std::string regions_command(const Dataset& d, const DerivedOutput& o, const RegionsArgs& a) {
  check_regions_args(a);
  const std::vector<Region> regions = parse_regions(a);
  std::vector<std::pair<std::size_t, std::size_t>> diffs;
  for (const std::string& t : a.differences) diffs.push_back(parse_difference(t, regions));
  // One bin per region; its profile is the region's average [3.16]–[3.22].
  std::vector<ProfileOptions> opts;
  for (const Region& r : regions) {
    ProfileOptions po;
    po.bins = bins_from_options(d, a.axis, 1, {r.lo, r.hi}, a.center, true);
    if (!a.z_range.empty()) restrict_to_layer(po.bins, d, a.z_range);
    po.include_fixed = o.include_fixed;
    po.all_species = true;
    opts.push_back(po);
  }
  // The flux along the region's axis: the binned component (the radial one, v, for shells).
  const int component = opts[0].bins.axis == Axis::r ? 1 : static_cast<int>(opts[0].bins.axis);
  std::vector<TimeWindow> windows;
  if (a.window > 0.0) {
    windows = time_windows(d, o.from, o.to, a.window);
  } else {
    const double t0 = std::isfinite(o.from) ? o.from : d.frames.front().time;
    const double t1 = std::isfinite(o.to) ? o.to : d.frames.back().time;
    windows.push_back({t0, t1, 0.5 * (t0 + t1), true});
  }
  NumericTable t;
  t.head = {"t", "t_from", "t_to", "frames"};
  const std::size_t S = d.species_names.size();
  for (const Region& r : regions) {
    t.head.push_back("f_mix_" + r.name);
    for (std::size_t q = 0; q < S; ++q) {
      const std::string& s = d.species_names[q];
      t.head.push_back(fmt::format("f_{}_{}", s, r.name));
      t.head.push_back(fmt::format("phi_{}_{}", s, r.name));
      t.head.push_back(fmt::format("flux_{}_{}", s, r.name));
    }
  }
  for (const auto& [A, B] : diffs) {
    const std::string ab = regions[A].name + "-" + regions[B].name;
    for (std::size_t q = 0; q < S; ++q) {
      t.head.push_back(fmt::format("phi_{}_{}", d.species_names[q], ab));
      t.head.push_back(fmt::format("flux_{}_{}", d.species_names[q], ab));
    }
  }
  int skipped = 0;
  for (const TimeWindow& w : windows) {
    int frames = 0;
    for (const Frame& f : d.frames) frames += f.time >= w.from && (w.last ? f.time <= w.to : f.time < w.to);
    if (frames == 0) {
      ++skipped;
      continue;
    }
    std::vector<RegionValues> values;
    for (ProfileOptions po : opts) {
      po.t_from = w.from;
      po.t_to = w.to;
      po.t_to_exclusive = !w.last;
      values.push_back(region_values(compute_profiles(d, po), d, component));
    }
    std::vector<double> row{w.centre, w.from, w.to, static_cast<double>(frames)};
    for (const RegionValues& v : values) {
      row.push_back(v.f_mix);
      for (std::size_t q = 0; q < S; ++q) {
        row.push_back(v.f[q]);
        row.push_back(v.phi[q]);
        row.push_back(v.flux[q]);
      }
    }
    for (const auto& [A, B] : diffs) {
      for (std::size_t q = 0; q < S; ++q) {
        row.push_back(values[A].phi[q] - values[B].phi[q]);
        row.push_back(values[A].flux[q] - values[B].flux[q]);
      }
    }
    t.rows.push_back(std::move(row));
  }
  if (t.rows.empty()) throw InputError(fmt::format("{}: no time window has a frame", d.source));
  write_file_atomically(o.out, table_csv_text(t));
  return fmt::format("regions: {} regions, {} windows{} → {}", regions.size(), t.rows.size(),
                     skipped ? fmt::format(" ({} without frames skipped)", skipped) : "", o.out);
}

}  // namespace demix::analysis
