#include "demix/continuum/bootstrap.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "demix/core/error.hpp"

namespace demix::continuum {

double lag1_autocorrelation(const std::vector<std::vector<double>>& rows) {
  double lag = 0, sum2 = 0;
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (std::size_t j = 0; j < rows[k].size(); ++j) {
      const double e = rows[k][j];
      if (std::isnan(e)) continue;
      sum2 += e * e;
      if (k + 1 < rows.size() && !std::isnan(rows[k + 1][j])) lag += e * rows[k + 1][j];
    }
  return sum2 > 0.0 ? lag / sum2 : 0.0;
}

int automatic_block_length(double r, int n) {
  if (n < 2) return 1;
  const int cap = std::max(1, n / 2);
  if (!(r > 0.0)) return 1;
  r = std::min(r, 0.999);
  const double b = std::cbrt(6.0 * r * r / ((1.0 - r * r) * (1.0 - r * r))) * std::cbrt(static_cast<double>(n));
  return std::clamp(static_cast<int>(std::ceil(b)), 1, cap);
}

std::string scheme_name(BootstrapScheme s) { return std::string(name_of(kBootstrapSchemes, s)); }

BootstrapScheme parse_bootstrap_scheme(const std::string& s) {
  return parse_name(kBootstrapSchemes, "--bootstrap-scheme", s);
}

BootstrapResult block_bootstrap(const std::vector<std::vector<double>>& model,
                                const std::vector<std::vector<double>>& residual, const BootstrapOptions& options,
                                const Refit& refit) {
  if (options.replicates < 0)
    throw InputError(fmt::format("--bootstrap {}: the number of replicates must be >= 0", options.replicates));
  if (options.block_length < 0)
    throw InputError(fmt::format("--block-length {}: must be >= 0 (0: automatic)", options.block_length));
  const auto n = static_cast<int>(residual.size());
  if (model.size() != residual.size())
    throw InputError("bootstrap: model and residual maps differ in their number of frames");
  BootstrapResult out;
  out.lag1 = lag1_autocorrelation(residual);
  out.block_length = options.block_length > 0 ? options.block_length : automatic_block_length(out.lag1, n);
  if (options.block_length > n)
    throw InputError(fmt::format("--block-length {}: longer than the {} fitted frames", options.block_length, n));
  if (options.replicates == 0 || n == 0) return out;
  const int blocks = (n + out.block_length - 1) / out.block_length;
  std::mt19937_64 rng(options.seed);
  std::vector<std::vector<double>> params;
  std::vector<std::vector<double>> rows = model;
  const std::size_t width = n > 0 ? residual.front().size() : 0;
  for (int b = 0; b < options.replicates; ++b) {
    if (options.scheme == BootstrapScheme::cells) {
      // One random sign per cell on its whole residual series.
      for (std::size_t j = 0; j < width; ++j) {
        const double w = (rng() >> 63) != 0 ? 1.0 : -1.0;
        for (std::size_t k = 0; k < residual.size(); ++k)
          rows[k][j] =
              std::isnan(residual[k][j]) ? std::numeric_limits<double>::quiet_NaN() : model[k][j] + w * residual[k][j];
      }
      std::vector<double> p = refit(rows);
      if (p.empty()) {
        ++out.failed;
      } else {
        params.push_back(std::move(p));
      }
      continue;
    }
    int row = 0;
    for (int blk = 0; blk < blocks && row < n; ++blk) {
      // Uniform start in 0 … n−1 (the modulo bias of a 64-bit draw is below 1e-17 here).
      const auto start = static_cast<int>(rng() % static_cast<std::uint64_t>(n));
      for (int l = 0; l < out.block_length && row < n; ++l, ++row) {
        const auto src = static_cast<std::size_t>((start + l) % n);
        const auto dst = static_cast<std::size_t>(row);
        for (std::size_t j = 0; j < rows[dst].size(); ++j) {
          const double e = j < residual[src].size() ? residual[src][j] : std::numeric_limits<double>::quiet_NaN();
          // No data in the map here, or none in the resampled cell: none in the replicate.
          rows[dst][j] = std::isnan(residual[dst][j]) || std::isnan(e) ? std::numeric_limits<double>::quiet_NaN()
                                                                       : model[dst][j] + e;
        }
      }
    }
    std::vector<double> p = refit(rows);
    if (p.empty()) {
      ++out.failed;
      continue;
    }
    params.push_back(std::move(p));
  }
  out.replicates = static_cast<int>(params.size());
  if (params.empty()) return out;
  const std::size_t np = params.front().size();
  out.mean.assign(np, 0.0);
  for (const auto& p : params)
    for (std::size_t i = 0; i < np; ++i) out.mean[i] += p[i] / static_cast<double>(params.size());
  out.covariance.assign(np, std::vector<double>(np, std::numeric_limits<double>::quiet_NaN()));
  out.std_errors.assign(np, std::numeric_limits<double>::quiet_NaN());
  if (params.size() < 2) return out;
  for (std::size_t a = 0; a < np; ++a)
    for (std::size_t c = 0; c < np; ++c) {
      double s = 0;
      for (const auto& p : params) s += (p[a] - out.mean[a]) * (p[c] - out.mean[c]);
      out.covariance[a][c] = s / static_cast<double>(params.size() - 1);
    }
  for (std::size_t a = 0; a < np; ++a) out.std_errors[a] = std::sqrt(out.covariance[a][a]);
  return out;
}

}  // namespace demix::continuum
