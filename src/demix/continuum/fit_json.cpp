#include "demix/continuum/fit_json.hpp"

#include "demix/fit/report.hpp"

namespace demix::continuum {

namespace {

nlohmann::json finite_or_null(double v) { return fit::number_or_null(v); }

template <class Result>
void add_fit_json_of(nlohmann::json& out, const Result& r, bool first_frame, const std::string& command) {
  nlohmann::json cov = nlohmann::json::array();
  nlohmann::json raw = nlohmann::json::object();
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    out[r.names[i]] = finite_or_null(r.values[i]);
    out[r.names[i] + "_std_error"] = finite_or_null(r.std_errors[i]);
    raw[r.names[i]] = finite_or_null(r.raw_values[i]);
    raw[r.names[i] + "_std_error"] = finite_or_null(r.raw_std_errors[i]);
  }
  raw["optimizer_converged"] = r.optimizer_converged;
  raw["optimizer_status"] = r.optimizer_status;
  raw["condition"] = finite_or_null(r.condition);
  if (!r.converged) fit::warn_not_a_result(command, r.reason);
  for (const auto& row : r.covariance) {
    nlohmann::json jr = nlohmann::json::array();
    for (const double v : row) jr.push_back(finite_or_null(v));
    cov.push_back(jr);
  }
  out["parameters"] = r.names;
  out["covariance"] = cov;
  out["rss"] = r.rss;
  out["residual_std"] = r.residual_std;
  out["residual_rms"] = r.residual_rms;
  out["points"] = r.points;
  out["missing_cells"] = r.missing;
  out["residual_autocorrelation"] = r.residual_autocorrelation;
  out["std_error_inflation"] = r.std_error_inflation;
  out["dof"] = r.dof;
  out["converged"] = r.converged;
  out["reason"] = r.reason;
  out["raw"] = raw;
  out["model_evaluations"] = r.evaluations;
  out["phi0"] = r.phi0;
  out["start"] = first_frame ? "first_frame" : "uniform";
  out["fitted_frames"] = r.fitted_frames;
}

}  // namespace

void add_fit_json(nlohmann::json& out, const FitResult& r, bool first_frame, const std::string& command) {
  add_fit_json_of(out, r, first_frame, command);
}

void add_fit_json(nlohmann::json& out, const Fit2DResult& r, bool first_frame, const std::string& command) {
  add_fit_json_of(out, r, first_frame, command);
}

void add_bootstrap_json(nlohmann::json& out, const std::vector<std::string>& names, const BootstrapResult& b,
                        const BootstrapOptions& o) {
  for (std::size_t i = 0; i < names.size(); ++i)
    out[names[i] + "_err_bootstrap"] =
        i < b.std_errors.size() ? finite_or_null(b.std_errors[i]) : nlohmann::json(nullptr);
  nlohmann::json cov = nlohmann::json::array();
  for (const auto& row : b.covariance) {
    nlohmann::json jr = nlohmann::json::array();
    for (const double v : row) jr.push_back(finite_or_null(v));
    cov.push_back(jr);
  }
  out["bootstrap_covariance"] = b.covariance.empty() ? nlohmann::json(nullptr) : cov;
  out["bootstrap_replicates"] = b.replicates;
  out["bootstrap_failed"] = b.failed;
  out["bootstrap_seed"] = o.seed;
  out["bootstrap_scheme"] = scheme_name(o.scheme);
  out["block_length"] = b.block_length;
  out["block_length_source"] = o.block_length > 0 ? "given" : "automatic";
  out["residual_lag1_autocorrelation"] = b.lag1;
}

nlohmann::json projection_json(const FlowProjection& p) {
  return {{"removed_fraction", p.removed_fraction},
          {"norm_original", p.norm_original},
          {"norm_removed", p.norm_removed},
          {"divergence_before", p.divergence_before},
          {"divergence_after", p.divergence_after}};
}

}  // namespace demix::continuum
