#pragma once
// The fit JSON of `demix analyze index` and `erf` (docs/analysis.md, "Fits that are not a
// result"): the reported parameters (null for a non-result), the verdict and, under "raw", the
// optimiser's own numbers.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "demix/analysis/curve_fit.hpp"
#include "demix/analysis/shear_band.hpp"

namespace demix::analysis {

/// `{name: {value, error}}` of a fit's parameters.
nlohmann::json parameters_json(const std::vector<std::string>& names, const std::vector<double>& values,
                               const std::vector<double>& errors);

/// The fit of the segregation index: parameters, names, covariance, residual statistics, verdict.
nlohmann::json curve_fit_json(const CurveFit& f);

/// One slice's erf fit: its z range, R_c, W (null for a non-result), the prediction, the verdict.
nlohmann::json erf_slice_json(double z_lo, double z_hi, double z_center, const ShearBandFit& f, double predicted);

}  // namespace demix::analysis
