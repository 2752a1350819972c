// `analyze clusters` and `analyze index` (derived_commands.hpp).
#include <fmt/format.h>

#include "demix/analysis/bins_option.hpp"
#include "demix/analysis/clusters.hpp"
#include "demix/analysis/derived_commands.hpp"
#include "demix/analysis/fit_json.hpp"
#include "demix/analysis/segregation_index.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"
#include "demix/fit/report.hpp"

namespace demix::analysis {

namespace {

/// The index CSV: time, step, bins_used, mean_phi, sigma (and sigma_fit, the fitted curve).
NumericTable index_table(const IndexSeries& s, const IndexArgs& a, const CurveFit& fit) {
  NumericTable t;
  t.head = {"time", "step", "bins_used", "mean_phi", "sigma"};
  if (!a.fit.empty()) t.head.push_back("sigma_fit");
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    t.rows.push_back(
        {s.time[k], static_cast<double>(s.step[k]), static_cast<double>(s.bins_used[k]), s.mean_phi[k], s.sigma[k]});
    if (a.fit == "one") {
      t.rows.back().push_back(index_one_stage(s.time[k] - a.t0, fit.values[0], fit.values[1], fit.values[2]));
    } else if (a.fit == "two") {
      t.rows.back().push_back(
          index_two_stage(s.time[k] - a.t0, fit.values[0], fit.values[1], fit.values[2], fit.values[3], fit.values[4]));
    }
  }
  return t;
}

/// The fit JSON of the index with its model, formula and binning.
nlohmann::json index_fit_json(const IndexArgs& a, const CurveFit& fit) {
  nlohmann::json j = curve_fit_json(fit);
  j["model"] = a.fit == "one" ? "one_stage" : "two_stage";
  j["formula"] = a.fit == "one" ? "sigma_F - sigma_delta*exp(-(t-t0)/tau)"
                                : "sigma_F - sigma_delta1*exp(-(t-t0)/tau1) - sigma_delta2*exp(-(t-t0)/tau2)";
  j["t0"] = a.t0;
  j["species"] = a.species;
  j["axis"] = a.axis;
  j["bins"] = a.bins;
  j["range"] = a.range;
  return j;
}

}  // namespace

std::string clusters_command(const Dataset& d, const DerivedOutput& o, const ClustersArgs& a) {
  ClusterOptions co;
  co.include_fixed = o.include_fixed;
  co.t_from = o.from;
  co.t_to = o.to;
  const ClusterSeries s = compute_clusters(d, co);
  write_clusters_csv(s, o.out);
  if (!a.sizes.empty()) write_cluster_sizes_csv(s, a.sizes);
  double mean_largest = 0;
  for (const auto& f : s.frames) mean_largest += f.largest_fraction();
  return fmt::format("clusters: {} frames, mean N_cm/N = {:.4g} → {}", s.frames.size(),
                     mean_largest / static_cast<double>(s.frames.size()), o.out);
}

void check_index_args(const IndexArgs& a) {
  if (a.species.empty()) throw InputError("--species NAME is required: the species whose concentration is indexed");
  if (!a.fit.empty() && a.fit != "one" && a.fit != "two")
    throw InputError(fmt::format("--fit '{}': allowed: one, two", a.fit));
  if (!a.json.empty() && a.fit.empty()) throw InputError("--json needs --fit one|two");
}

std::string index_command(const Dataset& d, const DerivedOutput& o, const IndexArgs& a) {
  check_index_args(a);
  IndexOptions io;
  io.bins = bins_from_options(d, a.axis, a.bins, a.range, a.center, false);
  io.species = a.species;
  io.include_fixed = o.include_fixed;
  io.t_from = o.from;
  io.t_to = o.to;
  const IndexSeries s = compute_segregation_index(d, io);
  CurveFit fit;
  if (!a.fit.empty()) {
    fit = a.fit == "one" ? fit_index_one_stage(s.time, s.sigma, a.t0) : fit_index_two_stage(s.time, s.sigma, a.t0);
  }
  write_file_atomically(o.out, table_csv_text(index_table(s, a, fit)));
  if (!a.json.empty()) write_file_atomically(a.json, index_fit_json(a, fit).dump(2) + "\n");
  std::string fitted;
  if (!a.fit.empty()) {
    if (!fit.converged) fit::warn_not_a_result(fmt::format("analyze index: the {}-stage fit", a.fit), fit.reason);
    for (std::size_t k = 0; k < fit.names.size(); ++k)
      fitted += fmt::format(", {} = {:.4g} ± {:.2g}", fit.names[k], fit.values[k], fit.errors[k]);
  }
  return fmt::format("index: {} frames{} → {}", s.time.size(), fitted, o.out);
}

}  // namespace demix::analysis
