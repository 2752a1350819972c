#pragma once
// The profiles' derivative columns (internal to demix_analysis; docs/analysis.md, "Rheology" and
// "Momentum balance"): central differences over the bin centres, and the momentum balance term by
// term from the sums compute_profiles accumulates per frame.
#include <array>
#include <vector>

#include "demix/analysis/profiles.hpp"

namespace demix::analysis {

/// Central differences of q over the bin centres c (one-sided at the ends); NaN where a
/// neighbour is NaN.
std::vector<double> gradient(const std::vector<double>& q, const std::vector<double>& c);

/// The momentum balance along the binned axis a for each component b, in a time window of
/// `frames` frames spanning `span` seconds (see momentum_balance.cpp); appends its columns to
/// p.extra. flux_sum: Σ_frames Σ_j V_j v_a v_b per bin; first/last: Σ_j V_j v of the window's
/// first and last frame.
void add_momentum_balance(Profiles& p, const Bins& bins, const ProfileOptions& o, const std::vector<Sym6>& flux_sum,
                          const std::vector<std::array<double, 3>>& first,
                          const std::vector<std::array<double, 3>>& last, double frames, double span);

}  // namespace demix::analysis
