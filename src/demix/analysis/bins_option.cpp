#include "demix/analysis/bins_option.hpp"

#include <fmt/format.h>

#include <numbers>

#include "demix/core/error.hpp"

namespace demix::analysis {

Bins bins_from_options(const Dataset& d, const std::string& axis, int n, const std::vector<double>& range,
                       const std::vector<double>& center, bool need_volume) {
  if (n < 1) throw InputError(fmt::format("--bins {}: must be >= 1 (--bins N is required)", n));
  if (range.size() != 2 || !(range[1] > range[0])) throw InputError("--range LO HI: needs two numbers with LO < HI");
  Bins b;
  b.n = n;
  b.lo = range[0];
  b.hi = range[1];
  b.axis = parse_name(kAxisNames, "--axis", axis);
  if (b.axis == Axis::r) {
    if (b.lo < 0) throw InputError(fmt::format("--range {} {}: r must be >= 0", b.lo, b.hi));
    b.cx = center[0];
    b.cy = center[1];
    if (d.box.known) b.extent = d.box.length(2);
    if (d.box.sector_angle > 0.0) b.turn_fraction = d.box.sector_angle / (2.0 * std::numbers::pi);
    return b;
  }
  if (need_volume && !d.box.known)
    throw InputError(fmt::format(
        "{}: the box is not known (no config.toml beside it): give --box XLO XHI YLO YHI ZLO ZHI", d.source));
  if (d.box.known) {
    if (need_volume && d.box.sector_angle > 0.0) {
      throw InputError(
          fmt::format("{}: the run is a periodic sector; slab bins (--axis x, y, z) would need the "
                      "sector's cross-section",
                      d.source));
    }
    const int a = static_cast<int>(b.axis);
    b.extent = d.box.length((a + 1) % 3) * d.box.length((a + 2) % 3);
    if (d.box.periodic[static_cast<std::size_t>(a)]) {
      b.periodic = true;
      b.period_lo = d.box.lo[a];
      b.period = d.box.length(a);
    }
  }
  return b;
}

void restrict_to_layer(Bins& b, const Dataset& d, const std::vector<double>& z_range) {
  if (z_range.size() != 2 || !(z_range[1] > z_range[0]))
    throw InputError("--z-range LO HI: needs two numbers with LO < HI");
  if (b.axis == Axis::z) throw InputError("--z-range: the bins are along z already; use --range");
  b.n2 = 1;
  b.axis2 = Axis::z;
  b.lo2 = z_range[0];
  b.hi2 = z_range[1];
  b.restrict_only = true;
  if (!d.box.known) return;
  if (d.box.periodic[2]) {
    b.periodic2 = true;
    b.period2 = d.box.length(2);
  }
  if (b.axis != Axis::r) b.extent = d.box.length(3 - static_cast<int>(b.axis) - 2);
}

}  // namespace demix::analysis
