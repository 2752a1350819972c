#pragma once
// The least-squares and bootstrap machinery shared by the fits of the 1-D (fit.cpp) and 2-D
// (fit2d.cpp) models to space–time maps: the count and mean of a map's defined cells, the default
// time step, Levenberg–Marquardt with the fits' tolerances (the project's solver,
// fit/least_squares.hpp), the residual statistics, the covariance s² (JᵀJ)⁻¹, the verdict of a fit
// (fit/verdict.hpp), the AR(1) inflation factor of the standard errors and the refit of bootstrap
// replicates. Internal to the continuum library.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "demix/continuum/bootstrap.hpp"
#include "demix/continuum/eigen.hpp"
#include "demix/core/error.hpp"
#include "demix/fit/least_squares.hpp"
#include "demix/fit/verdict.hpp"

namespace demix::continuum::fit_common {

using Rows = std::vector<std::vector<double>>;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Distinct sorted values of v (exact comparison: the map's columns come from one writer).
inline std::vector<double> distinct(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// Number of defined (not NaN) cells in rows[from …].
inline int defined_in(const Rows& rows, std::size_t from) {
  int n = 0;
  for (std::size_t k = from; k < rows.size(); ++k)
    for (const double v : rows[k]) n += std::isnan(v) ? 0 : 1;
  return n;
}

/// Mean of the defined cells in rows[from …]; NaN if there are none.
inline double mean_defined(const Rows& rows, std::size_t from) {
  double s = 0;
  int n = 0;
  for (std::size_t k = from; k < rows.size(); ++k)
    for (const double v : rows[k])
      if (!std::isnan(v)) {
        s += v;
        ++n;
      }
  return n > 0 ? s / n : kNaN;
}

/// Default step: 1/20 of the smallest frame interval (BDF2, second order in time), the first
/// interval counted from t_start.
inline double default_dt_max(const std::vector<double>& times, double t_start) {
  double gap = times.front() > t_start ? times.front() - t_start : std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < times.size(); ++k) gap = std::min(gap, times[k] - times[k - 1]);
  return std::isfinite(gap) ? gap / 20.0 : 1.0;
}

/// The start of the model: φ0 and the initial cell values at t_start.
struct Start {
  double phi0 = 0;
  std::vector<double> initial;
  double t_start = 0.0;
};

/// The start of a fit of the map (times, phi) with `cells` cells: from the first frame (its mean in
/// the cells without data; at least 2 frames), the uniform `phi0` (0 ≤ phi0 ≤ 1) or, for phi0 < 0,
/// the uniform mean of the map. `what` names the map in the errors; `no_first_frame_data` is the
/// error for a first frame without data.
inline Start model_start(const std::vector<double>& times, const Rows& phi, std::size_t cells, bool from_first_frame,
                         double phi0, const std::string& what, const std::string& no_first_frame_data) {
  Start st;
  if (from_first_frame) {
    if (times.size() < 2) throw InputError(what + ": starting from the first frame needs at least 2 frames");
    st.phi0 = mean_defined({phi.front()}, 0);
    if (std::isnan(st.phi0)) throw InputError(no_first_frame_data);
    st.initial = phi.front();
    for (double& v : st.initial)
      if (std::isnan(v)) v = st.phi0;
    st.t_start = times.front();
  } else if (phi0 >= 0.0) {
    if (!(phi0 <= 1.0)) throw InputError(fmt::format("--phi0 {}: allowed 0 <= phi0 <= 1", phi0));
    st.phi0 = phi0;
  } else {
    st.phi0 = mean_defined(phi, 0);
    if (std::isnan(st.phi0)) throw InputError(what + ": every cell is nan (no data)");
  }
  if (st.initial.empty()) st.initial.assign(cells, st.phi0);
  return st;
}

/// Runs eval() (one model evaluation of an LM functor): 0, or −1 if the solver failed.
template <class Eval>
int guarded(const Eval& eval) {
  try {
    eval();
  } catch (const SimulationError&) {
    return -1;
  }
  return 0;
}

/// The solver's outcome as the fits keep it.
struct Minimum {
  bool converged = false;  ///< stopped on a tolerance
  std::string status;      ///< the stop in words
};

/// Levenberg–Marquardt (fit/least_squares.hpp) from x with the fits' tolerances (xtol 1e-10,
/// ftol 1e-12, 400 evaluations) and a central-difference Jacobian in the internal variables; f is
/// a functor with inputs(), values() and operator()(x, r) returning 0, or −1 where the model
/// cannot be evaluated.
template <class F>
Minimum minimize(const F& f, Eigen::VectorXd& x) {
  fit::Problem problem;
  problem.parameters = f.inputs();
  problem.residuals = f.values();
  problem.residual = [&f](const Eigen::VectorXd& v, Eigen::VectorXd& r) { return f(v, r) == 0; };
  const fit::Solution s = fit::minimize(problem, x, {1e-10, 1e-12, 400});
  x = s.x;
  return {s.converged, s.status_text};
}

/// Jacobian (m × p) in the physical parameters `values` by central differences with the step
/// 1e-5 scale(k), scale(k) = max(|values[k]|, step_floor(k)); residual(v, out) evaluates at v.
template <class Residual, class Floor>
Eigen::MatrixXd physical_jacobian(const std::vector<double>& values, Eigen::Index m, const Residual& residual,
                                  const Floor& step_floor) {
  const auto p = static_cast<int>(values.size());
  Eigen::VectorXd fp(m), fm(m);
  Eigen::MatrixXd jac(m, p);
  for (int k = 0; k < p; ++k) {
    std::vector<double> hi = values, lo = values;
    const auto kk = static_cast<std::size_t>(k);
    const double step = 1e-5 * std::max(std::abs(values[kk]), step_floor(k));
    hi[kk] += step;
    lo[kk] -= step;
    residual(hi, fp);
    residual(lo, fm);
    jac.col(k) = (fp - fm) / (2.0 * step);
  }
  return jac;
}

/// Points, degrees of freedom, RSS, sqrt(RSS/dof), sqrt(RSS/points) and the covariance
/// s² (JᵀJ)⁻¹ (fit/least_squares.hpp) of a fit result r at its raw optimum: r.covariance,
/// r.raw_std_errors (NaN if undefined), r.condition. Returns the covariance for the verdict.
template <class Result>
fit::Covariance set_statistics(Result& r, const Eigen::VectorXd& f0, const Eigen::MatrixXd& jac) {
  const auto m = static_cast<int>(jac.rows());
  const auto p = static_cast<int>(jac.cols());
  r.points = m;
  r.dof = m - p;
  r.rss = f0.squaredNorm();
  r.residual_std = std::sqrt(r.rss / r.dof);
  r.residual_rms = std::sqrt(r.rss / m);
  fit::Covariance c = fit::covariance(jac, r.rss, r.dof, r.names);
  r.covariance = c.matrix;
  r.raw_std_errors = c.errors;
  r.condition = c.condition;
  return c;
}

/// The verdict of a continuum map fit (fit/verdict.hpp): the generic checks, and D inside the range
/// a map can resolve — its diffusion length over the fitted time sqrt(D T) between 1e-3 of the
/// smallest cell size h and 1e3 times the domain size L, i.e. 1e-6 h²/T < D < 1e6 L²/T (the log
/// parametrisation of D has no bound of its own: an optimiser that drives D towards 0 or ∞ ends
/// there) — and determined (standard error < D). q and s_g have no bounds (any sign is
/// meaningful); their errors and the conditioning judge them. Sets r.converged, r.reason and the
/// reported values (NaN for a non-result).
template <class Result>
void conclude(Result& r, const Minimum& min, const fit::Covariance& c, double h, double length, double span) {
  r.optimizer_converged = min.converged;
  r.optimizer_status = min.status;
  fit::Verdict v = fit::generic_verdict(min.converged, min.status, c, r.names);
  const double d = r.raw_values[1];
  if (span > 0) {
    fit::check_bounds(v, "D", d, 1e-6 * h * h / span, 1e6 * length * length / span,
                      fmt::format("the map resolves 1e-6 h^2/T < D < 1e6 L^2/T, h = {:.3g} m, L = {:.3g} m, "
                                  "T = {:.3g} s",
                                  h, length, span));
  } else {
    v.fail("the map spans no time after the model's start (T = 0): D is not resolved");
  }
  fit::check_determined(v, "D", d, r.raw_std_errors[1]);
  r.converged = v.converged();
  r.reason = v.reason();
  r.values = r.raw_values;
  r.std_errors = r.raw_std_errors;
  fit::withhold(v, r.values);
  fit::withhold(v, r.std_errors);
}

/// sqrt((1 + r)/(1 − r)) for the lag-1 autocorrelation r (capped at 0.999), 1 for r ≤ 0.
inline double std_error_inflation(double r) {
  const double rho = std::min(r, 0.999);
  return rho > 0.0 ? std::sqrt((1.0 + rho) / (1.0 - rho)) : 1.0;
}

/// The moving-block bootstrap of a fit (bootstrap.hpp) over the rows first … of the best-fit
/// model and residual maps: a replicate is `map` with those rows replaced, refitted by
/// fit(replicate) (a result with converged and values); a failed or unconverged refit is left out.
template <class Map, class Fit>
BootstrapResult refit_bootstrap(const Map& map, const Rows& model, const Rows& residual, std::size_t first,
                                const BootstrapOptions& options, const Fit& fit) {
  const auto from = static_cast<std::ptrdiff_t>(first);
  const Rows model_rows(model.begin() + from, model.end());
  const Rows residual_rows(residual.begin() + from, residual.end());
  return block_bootstrap(model_rows, residual_rows, options, [&](const Rows& rows) -> std::vector<double> {
    Map rep = map;
    std::copy(rows.begin(), rows.end(), rep.phi.begin() + from);
    try {
      const auto fr = fit(rep);
      if (!fr.converged) return {};
      return fr.values;
    } catch (const SimulationError&) {
      return {};
    }
  });
}

}  // namespace demix::continuum::fit_common
