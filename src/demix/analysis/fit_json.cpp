#include "demix/analysis/fit_json.hpp"

#include "demix/fit/report.hpp"

namespace demix::analysis {

using fit::number_or_null;

nlohmann::json parameters_json(const std::vector<std::string>& names, const std::vector<double>& values,
                               const std::vector<double>& errors) {
  nlohmann::json p = nlohmann::json::object();
  for (std::size_t a = 0; a < names.size(); ++a)
    p[names[a]] = {{"value", number_or_null(values[a])}, {"error", number_or_null(errors[a])}};
  return p;
}

nlohmann::json curve_fit_json(const CurveFit& f) {
  nlohmann::json cov = nlohmann::json::array();
  for (const auto& row : f.covariance) {
    nlohmann::json r = nlohmann::json::array();
    for (const double v : row) r.push_back(number_or_null(v));
    cov.push_back(r);
  }
  return {{"parameters", parameters_json(f.names, f.values, f.errors)},
          {"names", f.names},
          {"covariance", cov},
          {"rss", f.rss},
          {"residual_std", f.residual_std},
          {"points", f.points},
          {"dof", f.dof},
          {"converged", f.converged},
          {"reason", f.reason},
          {"covariance_ok", f.covariance_ok},
          {"raw",
           {{"parameters", parameters_json(f.names, f.raw_values, f.raw_errors)},
            {"optimizer_converged", f.optimizer_converged},
            {"optimizer_status", f.optimizer_status},
            {"condition", number_or_null(f.condition)}}}};
}

nlohmann::json erf_slice_json(double z_lo, double z_hi, double z_center, const ShearBandFit& f, double predicted) {
  return {{"z_lo", z_lo},
          {"z_hi", z_hi},
          {"z_center", z_center},
          {"R_c", number_or_null(f.Rc)},
          {"R_c_err", number_or_null(f.Rc_err)},
          {"W", number_or_null(f.W)},
          {"W_err", number_or_null(f.W_err)},
          {"points", f.points},
          {"r_fitted", {number_or_null(f.r_lo), number_or_null(f.r_hi)}},
          {"residual_std", number_or_null(f.residual_std)},
          {"R_c_pred", number_or_null(predicted)},
          {"converged", f.converged},
          {"reason", f.reason},
          {"raw",
           {{"R_c", number_or_null(f.Rc_raw)},
            {"R_c_err", number_or_null(f.Rc_err_raw)},
            {"W", number_or_null(f.W_raw)},
            {"W_err", number_or_null(f.W_err_raw)}}}};
}

}  // namespace demix::analysis
