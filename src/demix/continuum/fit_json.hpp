#pragma once
// The JSON of `demix continuum fit` and `fit2d` (docs/analysis.md, "Fits that are not a result"):
// the keys both share, the bootstrap's, and the projection of a mean flow.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "demix/continuum/bootstrap.hpp"
#include "demix/continuum/fit.hpp"
#include "demix/continuum/fit2d.hpp"
#include "demix/continuum/projection.hpp"

namespace demix::continuum {

/// The keys fit and fit2d share: each parameter and its <name>_std_error (null for a non-result),
/// `parameters`, `covariance` (at the raw optimum), the residual statistics, the verdict
/// (`converged`, `reason`), under `raw` the optimiser's own values, errors and stop, and the start
/// of the model. A non-result also prints one warning line (`command`) on stderr.
void add_fit_json(nlohmann::json& out, const FitResult& r, bool first_frame, const std::string& command);
void add_fit_json(nlohmann::json& out, const Fit2DResult& r, bool first_frame, const std::string& command);

/// The bootstrap keys of the fit JSON: <name>_err_bootstrap (null without replicates), the block
/// length, the replicates used and failed, the seed, the lag-1 autocorrelation and the covariance.
void add_bootstrap_json(nlohmann::json& out, const std::vector<std::string>& names, const BootstrapResult& b,
                        const BootstrapOptions& o);

/// The numbers of a flow projection (removed fraction, norms, divergence before and after).
nlohmann::json projection_json(const FlowProjection& p);

}  // namespace demix::continuum
