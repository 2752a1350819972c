#include "demix/analysis/curve_fit.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/NonLinearOptimization>

#include "demix/core/error.hpp"

namespace demix::analysis {

namespace {

struct Residuals {
  const std::vector<double>* t;
  const std::vector<double>* y;
  const CurveModel* model;
  int np;
  using Scalar = double;
  int inputs() const { return np; }
  int values() const { return static_cast<int>(t->size()); }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    const std::vector<double> p(x.data(), x.data() + x.size());
    for (std::size_t k = 0; k < t->size(); ++k) {
      f[static_cast<Eigen::Index>(k)] = (*model)((*t)[k], p, nullptr) - (*y)[k];
    }
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& j) const {
    jacobian(x, j);
    return 0;
  }
  void jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& j) const {
    const std::vector<double> p(x.data(), x.data() + x.size());
    std::vector<double> g(static_cast<std::size_t>(np));
    for (std::size_t k = 0; k < t->size(); ++k) {
      (*model)((*t)[k], p, g.data());
      for (int a = 0; a < np; ++a) j(static_cast<Eigen::Index>(k), a) = g[static_cast<std::size_t>(a)];
    }
  }
  double rss(const Eigen::VectorXd& x) const {
    Eigen::VectorXd f(values());
    (*this)(x, f);
    return f.squaredNorm();
  }
};

}  // namespace

CurveFit fit_curve(const std::vector<double>& t, const std::vector<double>& y, const CurveModel& model,
                   const std::vector<double>& start, const std::vector<std::string>& names) {
  const int np = static_cast<int>(start.size());
  if (t.size() != y.size()) throw InputError(fmt::format("fit: {} times but {} values", t.size(), y.size()));
  if (static_cast<int>(t.size()) <= np) {
    throw InputError(fmt::format("fit of {} parameters needs more than {} points, got {}", np, np, t.size()));
  }
  Residuals r{&t, &y, &model, np};
  Eigen::VectorXd x0 = Eigen::Map<const Eigen::VectorXd>(start.data(), np);
  Eigen::VectorXd x = x0;
  Eigen::LevenbergMarquardt<Residuals> lm(r);
  lm.parameters.xtol = 1e-12;
  lm.parameters.ftol = 1e-14;
  lm.parameters.maxfev = 4000;
  const auto status = lm.minimize(x);
  const double rss0 = r.rss(x0);
  double rss = r.rss(x);
  if (!std::isfinite(rss) || !(rss <= rss0) || !x.allFinite()) {
    x = x0;
    rss = rss0;
  }
  CurveFit out;
  out.names = names;
  out.values.assign(x.data(), x.data() + np);
  out.points = static_cast<int>(t.size());
  out.dof = out.points - np;
  out.rss = rss;
  out.residual_std = std::sqrt(rss / out.dof);
  out.converged = status == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::CosinusTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::FtolTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::XtolTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::GtolTooSmall;
  Eigen::MatrixXd j(static_cast<Eigen::Index>(t.size()), np);
  r.jacobian(x, j);
  const Eigen::MatrixXd jtj = j.transpose() * j;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(jtj);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.errors.assign(static_cast<std::size_t>(np), nan);
  out.covariance.assign(static_cast<std::size_t>(np), std::vector<double>(static_cast<std::size_t>(np), nan));
  if (lu.isInvertible()) {
    const Eigen::MatrixXd cov = lu.inverse() * (rss / out.dof);
    bool ok = true;
    for (int a = 0; a < np; ++a) {
      ok = ok && cov(a, a) >= 0 && std::isfinite(cov(a, a));
      for (int b = 0; b < np; ++b) out.covariance[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = cov(a, b);
    }
    if (ok) {
      for (int a = 0; a < np; ++a) out.errors[static_cast<std::size_t>(a)] = std::sqrt(cov(a, a));
      out.covariance_ok = true;
    }
  }
  return out;
}

}  // namespace demix::analysis
