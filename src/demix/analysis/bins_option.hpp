#pragma once
// Bins of the derived analyses from their options (--axis, --bins, --range, --center).
#include <string>
#include <vector>

#include "demix/analysis/bins.hpp"
#include "demix/analysis/dataset.hpp"

namespace demix::analysis {

/// `n` bins along x, y, z (slabs, with the box cross-section and periodicity of `d`) or r (shells
/// about `center`) over `range`; `need_volume`: slabs need the box. InputError naming the option.
Bins bins_from_options(const Dataset& d, const std::string& axis, int n, const std::vector<double>& range,
                       const std::vector<double>& center, bool need_volume);

/// Restricts 1-D bins `b` (its axis set, not z) to the height layer z_range[0] < z < z_range[1]
/// (`--z-range LO HI`): one cell of the second axis z that is written as 1-D bins (restrict_only;
/// periodic in z when the box is; slab volumes w × (HI − LO) × the box length along the third
/// axis). InputError naming --z-range for a bad range or bins along z.
void restrict_to_layer(Bins& b, const Dataset& d, const std::vector<double>& z_range);

}  // namespace demix::analysis
