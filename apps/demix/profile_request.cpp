#include "profile_request.hpp"

#include <fmt/format.h>

#include <numbers>
#include <ostream>

#include "analyze_input.hpp"
#include "demix/analysis/bins_option.hpp"
#include "demix/core/error.hpp"

namespace demix::app {

using namespace analysis;

std::string ProfileResult::summary() const {
  if (windows > 0) return fmt::format("{} windows of {} s with frames, {} bins", windows, window, bins);
  return fmt::format("{} frames ({} with contacts), {} species, {} bins", frames, contact_frames, species, bins);
}

namespace {

Axis axis_of(const std::string& a, const char* opt) { return parse_name(kAxisNames, opt, a); }

/// --grid A1,A2 (2-D cells) or --axis (1-D bins): the binned axes and their ranges.
void resolve_axes(const ProfileRequest& r, Bins& b, Axis& axis2, bool& grid) {
  if (r.range.empty()) throw InputError("analyze: --range LO HI is required");
  if (r.bins < 1) throw InputError(fmt::format("--bins {}: must be >= 1 (--bins N is required)", r.bins));
  if (r.range.size() != 2 || !(r.range[1] > r.range[0]))
    throw InputError("--range LO HI: needs two numbers with LO < HI");
  if (!(r.density > 0)) throw InputError(fmt::format("--density {}: must be > 0", r.density));
  // --grid A1,A2: 2-D cells, the first axis with --bins/--range, the second with --bins2/--range2.
  std::string axis = r.axis.empty() ? "y" : r.axis;
  axis2 = Axis::z;
  grid = !r.grid.empty();
  if (grid) {
    const std::vector<std::string> g = split_list(r.grid);
    if (g.size() != 2) throw InputError(fmt::format("--grid '{}': expected two axes A1,A2, e.g. r,z or y,z", r.grid));
    if (!r.axis.empty() && r.axis != g[0])
      throw InputError(
          fmt::format("--axis {} and --grid {}: the grid's first axis is the binned axis", r.axis, r.grid));
    axis = g[0];
    axis2 = axis_of(g[1], "--grid");
    if (axis2 == Axis::r) throw InputError(fmt::format("--grid '{}': r can only be the first axis (r,z)", r.grid));
    if (g[0] == g[1]) throw InputError(fmt::format("--grid '{}': the two axes must differ", r.grid));
    if (g[0] == "r" && axis2 != Axis::z)
      throw InputError(fmt::format("--grid '{}': shells (r) pair with z only", r.grid));
    if (r.bins2 < 1)
      throw InputError(fmt::format("--grid: --bins2 {}: must be >= 1 (the second axis's bins)", r.bins2));
    if (r.range2.size() != 2 || !(r.range2[1] > r.range2[0]))
      throw InputError("--grid: --range2 LO HI: needs two numbers with LO < HI (the second axis's range)");
    if (!r.z_range.empty()) throw InputError("--z-range is for 1-D bins; with --grid use --range2");
  } else if (r.bins2 != 0 || !r.range2.empty()) {
    throw InputError("--bins2/--range2 need --grid A1,A2");
  }
  b.axis = axis_of(axis, "--axis");
  b.n = r.bins;
  b.lo = r.range[0];
  b.hi = r.range[1];
}

/// The bins' volumes and periodicity from the box: shells, slabs, slab × slab cells, or z slabs
/// of a periodic sector's annulus.
void resolve_geometry(const Dataset& d, const ProfileRequest& r, Bins& b) {
  const bool sector = d.box.sector_angle > 0.0;
  if (b.n2 > 0) {
    const int a2 = static_cast<int>(b.axis2);
    if (d.box.periodic[static_cast<std::size_t>(a2)]) {
      b.periodic2 = true;
      b.period2 = d.box.length(a2);
    }
  }
  if (b.axis == Axis::r) {
    if (b.lo < 0) throw InputError("--range: r must be >= 0");
    if (r.center.size() != 2) throw InputError("--center: needs two numbers CX CY");
    b.cx = r.center[0];
    b.cy = r.center[1];
    b.extent = d.box.length(2);
    // A periodic sector holds Θ/2π of every shell (the particles across a face are images).
    if (sector) b.turn_fraction = d.box.sector_angle / (2.0 * std::numbers::pi);
    return;
  }
  const int a = static_cast<int>(b.axis);
  if (sector && (b.axis != Axis::z || b.n2 > 0)) {
    throw InputError(
        fmt::format("{}: the run is a periodic sector about z; slabs normal to x or y (also in a grid "
                    "or with --z-range) would cut the sector's faces; use --axis r (shells), --axis z "
                    "(levels) or --grid r,z",
                    d.source));
  }
  if (b.n2 > 0) {
    // Slab × slab: V = w1 w2 × the box length along the third axis.
    b.extent = d.box.length(3 - a - static_cast<int>(b.axis2));
  } else if (sector) {
    // A z slab of the sector R_i < r < R_o, 0 ≤ θ < Θ: cross-section Θ/2 (R_o² − R_i²).
    if (r.annulus.size() != 2 || !(r.annulus[1] > r.annulus[0]) || r.annulus[0] < 0)
      throw InputError(
          fmt::format("{}: a sector run binned along z needs the annulus R_i R_o (from config.toml of a "
                      "circular split-bottom run, or --annulus RI RO)",
                      d.source));
    b.extent = 0.5 * d.box.sector_angle * (r.annulus[1] * r.annulus[1] - r.annulus[0] * r.annulus[0]);
  } else {
    b.extent = d.box.length((a + 1) % 3) * d.box.length((a + 2) % 3);
  }
  if (d.box.periodic[static_cast<std::size_t>(a)]) {
    b.periodic = true;
    b.period_lo = d.box.lo[a];
    b.period = d.box.length(a);
  }
}

}  // namespace

void check_profile_request(const ProfileRequest& r) {
  Bins b;
  Axis axis2 = Axis::z;
  bool grid = false;
  resolve_axes(r, b, axis2, grid);
}

ProfileOptions profile_options(const Dataset& d, const ProfileRequest& r) {
  ProfileOptions po;
  Bins& b = po.bins;
  Axis axis2 = Axis::z;
  bool grid = false;
  resolve_axes(r, b, axis2, grid);
  if (!d.box.known)
    throw InputError(fmt::format(
        "{}: the box is not known (no config.toml beside it): give --box XLO XHI YLO YHI ZLO ZHI", d.source));
  // The second axis (a grid's, or the z slab of --z-range).
  if (!r.z_range.empty()) {
    restrict_to_layer(b, d, r.z_range);
  } else if (grid) {
    b.n2 = r.bins2;
    b.lo2 = r.range2[0];
    b.hi2 = r.range2[1];
  }
  b.axis2 = b.n2 > 0 ? (grid ? axis2 : Axis::z) : Axis::z;
  resolve_geometry(d, r, b);
  po.t_from = r.from;
  po.t_to = r.to;
  po.include_fixed = r.include_fixed;
  po.density = r.density;
  po.method = parse_name(kStressMethodNames, "--stress", r.stress);
  if (po.method == StressMethod::kernel && !(r.kernel_width > 0.0))
    throw InputError(fmt::format("--stress kernel needs --kernel-width W > 0 (m), got {}", r.kernel_width));
  if (r.kernel_width != 0.0 && po.method != StressMethod::kernel)
    throw InputError("--kernel-width is for --stress kernel");
  po.kernel_width = r.kernel_width;
  if (!r.flow.empty()) po.flow_axis = parse_name(kFlowAxisNames, "--flow", r.flow);
  po.balance = r.check_balance;
  if (!r.gravity.empty()) {
    if (!r.check_balance) throw InputError("--gravity is for --check-balance (the body-force term)");
    if (r.gravity.size() != 3) throw InputError("--gravity: needs three numbers GX GY GZ (m/s2)");
    po.gravity = {r.gravity[0], r.gravity[1], r.gravity[2]};
  }
  if (r.window != 0.0 && !(r.window > 0.0)) throw InputError(fmt::format("--window {}: must be > 0", r.window));
  return po;
}

ProfileResult compute_profile_request(const Dataset& d, const ProfileRequest& r, std::ostream& notes) {
  const ProfileOptions po = profile_options(d, r);
  ProfileResult out;
  out.bins = po.bins.count();
  if (r.window > 0.0) {
    // Space–time map: one row per (window, bin), a leading column t (window centre).
    out.table = window_map(d, po, r.window, notes);
    out.window = r.window;
    out.windows = static_cast<int>(out.table.rows.size() / static_cast<std::size_t>(out.bins));
    return out;
  }
  const Profiles p = compute_profiles(d, po);
  out.table = profile_table(p);
  out.frames = p.frames;
  out.contact_frames = p.contact_frames;
  out.species = static_cast<int>(p.species.size());
  return out;
}

}  // namespace demix::app
