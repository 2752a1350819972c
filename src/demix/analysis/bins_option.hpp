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

}  // namespace demix::analysis
