#pragma once
// Moving-block bootstrap over time for the fits of the continuum models to space–time maps
// (fit.hpp, fit2d.hpp). The residuals e(t_k, x_j) = φ_data − φ_model of a DEM map are strongly
// autocorrelated in time (the configuration noise of a bin persists over several windows), so the
// standard errors s² (JᵀJ)⁻¹, which assume independent residuals, are too small. The bootstrap
// keeps the correlation within blocks of L consecutive frames:
//   - the fitted frames k = 0 … n−1 of the residual map are treated as n rows (a row: every cell of
//     one frame, so the spatial correlation of a frame is kept as well);
//   - a replicate is the circular moving-block resample of the rows: ⌈n/L⌉ blocks of L
//     consecutive rows, each starting at a uniformly drawn row (indices wrap round modulo n, so
//     every row is equally likely, Politis & Romano 1992), cut to n rows;
//   - the replicate map is the best-fit model map plus the resampled residual rows (a cell
//     without data in the map, or whose resampled residual has none, has none in the replicate);
//   - it is refitted, and the spread (sample standard deviation, covariance) of the refitted
//     parameters over the replicates is the bootstrap error.
// Cutting the series into blocks loses the correlation across block edges: for a residual with
// correlation time τ frames the variance is underestimated by ≈ Σ|h|γ(h) / (L Σγ(h)) ≈ τ/L, which
// is large when the map has only a few correlation times (a DEM map of 20 windows at r ≈ 0.9).
// The scheme `cells` keeps each cell's whole residual series instead: the replicate is
// model + w_j e(t_k, x_j) with one random sign w_j = ±1 per cell (the wild cluster bootstrap, cells
// as clusters; Cameron, Gelbach & Miller 2008). It keeps every time correlation and the
// heteroscedasticity between cells, and assumes the cells' residuals independent of each other
// (not the rows' correlation across cells, which `blocks` keeps).
// Automatic block length (Politis & White 2004, corrected by Patton, Politis & White 2009, for the
// circular block bootstrap, evaluated for an AR(1) residual with lag-1 autocorrelation r):
//   L = ⌈ (6 r² / (1 − r²)²)^{1/3} n^{1/3} ⌉,  clamped to 1 ≤ L ≤ n/2  (L = 1 for r ≤ 0),
// the block length that minimises the mean squared error of the bootstrap variance of a mean; r is
// the pooled lag-1 autocorrelation of the residuals between consecutive frames of each cell.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "demix/core/enum_names.hpp"

namespace demix::continuum {

enum class BootstrapScheme { blocks, cells };

/// The names of the schemes (--bootstrap-scheme, the JSON key bootstrap_scheme).
inline constexpr std::array<NamedValue<BootstrapScheme>, 2> kBootstrapSchemes{
    {{"blocks", BootstrapScheme::blocks}, {"cells", BootstrapScheme::cells}}};

/// "blocks" or "cells"; and back (InputError naming the allowed values).
std::string scheme_name(BootstrapScheme s);
BootstrapScheme parse_bootstrap_scheme(const std::string& s);

struct BootstrapOptions {
  int replicates = 200;    ///< number of bootstrap replicates; 0: no bootstrap
  int block_length = 0;    ///< L in frames; 0: automatic (formula above); scheme blocks only
  std::uint64_t seed = 1;  ///< seed of the block draws (the same seed gives the same replicates)
  BootstrapScheme scheme = BootstrapScheme::blocks;
};

struct BootstrapResult {
  int replicates = 0;                           ///< replicates whose refit succeeded (used for the spread)
  int failed = 0;                               ///< replicates whose refit failed or did not converge (left out)
  int block_length = 0;                         ///< L used, frames
  double lag1 = 0.0;                            ///< lag-1 autocorrelation r the automatic L was computed from
  std::vector<double> mean, std_errors;         ///< over the successful replicates
  std::vector<std::vector<double>> covariance;  ///< sample covariance of the refitted parameters
};

/// Pooled lag-1 autocorrelation Σ e_{k,j} e_{k+1,j} / Σ e_{k,j}² over the rows (frames) of a
/// residual map (rows[k][j]); NaN cells are skipped (and break the pair).
double lag1_autocorrelation(const std::vector<std::vector<double>>& rows);

/// The automatic block length for n rows and lag-1 autocorrelation r (formula above).
int automatic_block_length(double r, int n);

/// Refits one replicate (the fitted rows of a map, same layout as `model`) and returns the
/// parameters, or an empty vector if the fit failed or did not converge.
using Refit = std::function<std::vector<double>(const std::vector<std::vector<double>>& rows)>;

/// The block bootstrap of the header: `model` and `residual` are the n fitted rows (residual NaN
/// where the map has no data). Throws InputError for bad options; with replicates = 0 it returns
/// the block length and r only.
BootstrapResult block_bootstrap(const std::vector<std::vector<double>>& model,
                                const std::vector<std::vector<double>>& residual, const BootstrapOptions& options,
                                const Refit& refit);

}  // namespace demix::continuum
