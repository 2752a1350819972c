#include "demix/fit/least_squares.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/SVD>
#include <unsupported/Eigen/NonLinearOptimization>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace demix::fit {

namespace {

/// Eigen's functor interface over a Problem; counts the residual evaluations.
struct Functor {
  using Scalar = double;
  const Problem* p;
  mutable int evaluations = 0;
  int inputs() const { return p->parameters; }
  int values() const { return p->residuals; }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    ++evaluations;
    return p->residual(x, r) && r.allFinite() ? 0 : -1;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& j) const {
    if (p->jacobian) return p->jacobian(x, j) ? 0 : -1;
    Eigen::VectorXd rp(values()), rm(values());
    for (Eigen::Index a = 0; a < x.size(); ++a) {
      const double step = 1e-6 * std::max(1.0, std::abs(x[a]));
      Eigen::VectorXd xp = x, xm = x;
      xp[a] += step;
      xm[a] -= step;
      if (!p->residual(xp, rp) || !p->residual(xm, rm)) return -1;
      j.col(a) = (rp - rm) / (2.0 * step);
    }
    return 0;
  }
};

}  // namespace

std::string status_text(int status) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (status) {
    case NotStarted:
      return "not started";
    case Running:
      return "running";
    case ImproperInputParameters:
      return "improper input parameters";
    case RelativeReductionTooSmall:
      return "relative reduction too small";
    case RelativeErrorTooSmall:
      return "relative error too small";
    case RelativeErrorAndReductionTooSmall:
      return "relative error and reduction too small";
    case CosinusTooSmall:
      return "gradient orthogonal to the residuals";
    case TooManyFunctionEvaluation:
      return "evaluation limit reached";
    case FtolTooSmall:
      return "no further reduction possible (ftol)";
    case XtolTooSmall:
      return "no further change possible (xtol)";
    case GtolTooSmall:
      return "gradient orthogonal to machine precision (gtol)";
    case UserAsked:
      return "the model could not be evaluated";
    default:
      return fmt::format("status {}", status);
  }
}

Solution minimize(const Problem& p, const Eigen::VectorXd& start, const Tolerances& tol) {
  if (!p.residual) throw std::invalid_argument("least squares: no residual function");
  if (p.parameters < 1 || p.residuals < p.parameters)
    throw std::invalid_argument(
        fmt::format("least squares: {} residuals cannot determine {} parameters", p.residuals, p.parameters));
  Functor f{&p};
  Eigen::LevenbergMarquardt<Functor> lm(f);
  lm.parameters.xtol = tol.xtol;
  lm.parameters.ftol = tol.ftol;
  lm.parameters.maxfev = tol.max_evaluations;
  Solution s;
  s.x = start;
  s.status = lm.minimize(s.x);
  using namespace Eigen::LevenbergMarquardtSpace;
  s.converged = (s.status >= RelativeReductionTooSmall && s.status <= CosinusTooSmall) ||
                (s.status >= FtolTooSmall && s.status <= GtolTooSmall);
  s.status_text = status_text(s.status);
  s.evaluations = f.evaluations;
  return s;
}

Covariance covariance(const Eigen::MatrixXd& jac, double rss, int dof, const std::vector<std::string>& names) {
  const auto np = static_cast<std::size_t>(jac.cols());
  Covariance c;
  c.matrix.assign(np, std::vector<double>(np, kNaN));
  c.errors.assign(np, kNaN);
  auto name = [&](Eigen::Index a) {
    const auto k = static_cast<std::size_t>(a);
    return k < names.size() ? names[k] : std::to_string(a);
  };
  if (dof <= 0) {
    c.problem = fmt::format("no degrees of freedom ({} points for {} parameters)", jac.rows(), jac.cols());
    return c;
  }
  if (!jac.allFinite() || !std::isfinite(rss)) {
    c.problem = "non-finite Jacobian or residuals";
    return c;
  }
  // Columns scaled to unit norm: a zero column is a parameter the residuals do not depend on.
  Eigen::VectorXd scale(jac.cols());
  std::string flat;
  for (Eigen::Index a = 0; a < jac.cols(); ++a) {
    const double n = jac.col(a).norm();
    scale[a] = n > 0 ? 1.0 / n : 0.0;
    if (!(n > 0)) flat += (flat.empty() ? "" : ", ") + name(a);
  }
  if (!flat.empty()) {
    c.problem = "singular Jacobian: the residuals do not depend on " + flat;
    return c;
  }
  const Eigen::MatrixXd js = jac * scale.asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(js, Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();  // descending
  const double smax = sv[0], smin = sv[sv.size() - 1];
  c.condition = smin > 0 ? (smax / smin) * (smax / smin) : std::numeric_limits<double>::infinity();
  if (!(c.condition <= 1e15)) {
    // The right singular vector of the smallest singular value: the degenerate combination.
    const Eigen::VectorXd v = svd.matrixV().col(sv.size() - 1);
    std::string which;
    for (Eigen::Index a = 0; a < v.size(); ++a)
      if (std::abs(v[a]) > 0.3) which += (which.empty() ? "" : ", ") + name(a);
    c.problem =
        fmt::format("singular Jacobian (condition number {:.3g}): {} not separately determined", c.condition, which);
    return c;
  }
  const Eigen::MatrixXd& vm = svd.matrixV();
  const Eigen::VectorXd inv2 = sv.cwiseProduct(sv).cwiseInverse();
  // (JᵀJ)⁻¹ = S V Σ⁻² Vᵀ S.
  const Eigen::MatrixXd cov =
      (rss / dof) * scale.asDiagonal() * (vm * inv2.asDiagonal() * vm.transpose()) * scale.asDiagonal();
  if (!cov.allFinite()) {
    c.problem = "non-finite covariance";
    return c;
  }
  for (std::size_t a = 0; a < np; ++a) {
    for (std::size_t b = 0; b < np; ++b)
      c.matrix[a][b] = cov(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
    c.errors[a] = std::sqrt(cov(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(a)));
  }
  c.defined = true;
  return c;
}

Verdict generic_verdict(bool optimizer_converged, const std::string& status, const Covariance& c,
                        const std::vector<std::string>& names) {
  Verdict v;
  check_optimizer(v, optimizer_converged, status);
  check_covariance(v, c.defined, c.condition, c.problem);
  if (c.defined) check_errors(v, names, c.errors);
  return v;
}

}  // namespace demix::fit
