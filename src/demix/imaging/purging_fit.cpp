#include "demix/imaging/purging_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unsupported/Eigen/NonLinearOptimization>

#include "demix/core/error.hpp"

namespace demix::imaging {

double purging_law(double t, double A0, double t0, double td) {
  return t > td ? A0 * (1.0 - std::exp(-(t - td) / t0)) : 0.0;
}

namespace {

struct LawResiduals {
  const std::vector<double>* t;
  const std::vector<double>* y;
  using Scalar = double;
  int inputs() const { return 3; }
  int values() const { return static_cast<int>(t->size()); }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    const double t0 = std::max(x[1], 1e-12);
    for (std::size_t i = 0; i < t->size(); ++i) {
      f[static_cast<Eigen::Index>(i)] = purging_law((*t)[i], x[0], t0, x[2]) - (*y)[i];
    }
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& j) const {
    jacobian(x, j);
    return 0;
  }
  void jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& j) const {
    const double a = x[0], t0 = std::max(x[1], 1e-12), td = x[2];
    for (std::size_t i = 0; i < t->size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      const double s = (*t)[i] - td;
      if (s > 0) {
        const double e = std::exp(-s / t0);
        j(k, 0) = 1.0 - e;
        j(k, 1) = -a * e * s / (t0 * t0);
        j(k, 2) = -a * e / t0;
      } else {
        j(k, 0) = j(k, 1) = j(k, 2) = 0.0;
      }
    }
  }
};

double sse(const std::vector<double>& t, const std::vector<double>& y, double a, double t0, double td) {
  double s = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double r = purging_law(t[i], a, t0, td) - y[i];
    s += r * r;
  }
  return s;
}

}  // namespace

PurgingFit fit_purging(const std::vector<double>& t, const std::vector<double>& y) {
  if (t.size() != y.size()) throw InputError("purging fit: times and widths differ in length");
  if (t.size() < 4) {
    throw InputError("purging fit needs at least 4 usable frames, got " + std::to_string(t.size()));
  }
  if (!std::any_of(y.begin(), y.end(), [](double v) { return v > 0; })) {
    throw InputError(
        "no purged zone found in any frame (width 0 throughout): check the annulus (--r-in/--r-out) "
        "and the cutoff");
  }
  const auto [tmin_it, tmax_it] = std::minmax_element(t.begin(), t.end());
  const double tmin = *tmin_it, tmax = *tmax_it, span = std::max(tmax - tmin, 1e-9);
  // Grid start: t_d over the record (and a little before), t_0 log-spaced; A_0 by linear least squares.
  double best = std::numeric_limits<double>::infinity(), ba = 0, bt0 = span, btd = tmin;
  for (int i = 0; i <= 40; ++i) {
    const double td = tmin - 0.2 * span + 1.1 * span * i / 40.0;
    for (int k = 0; k <= 30; ++k) {
      const double t0 = span * 1e-3 * std::pow(3e3, k / 30.0);
      double sg = 0, sgy = 0;
      for (std::size_t n = 0; n < t.size(); ++n) {
        const double g = purging_law(t[n], 1.0, t0, td);
        sg += g * g;
        sgy += g * y[n];
      }
      if (sg <= 0) continue;
      const double a = sgy / sg, s = sse(t, y, a, t0, td);
      if (s < best) {
        best = s;
        ba = a;
        bt0 = t0;
        btd = td;
      }
    }
  }
  Eigen::VectorXd x(3);
  x << ba, bt0, btd;
  LawResiduals f{&t, &y};
  Eigen::LevenbergMarquardt<LawResiduals> lm(f);
  lm.parameters.xtol = 1e-12;
  lm.parameters.ftol = 1e-14;
  lm.parameters.maxfev = 2000;
  lm.minimize(x);
  if (!(sse(t, y, x[0], std::max(x[1], 1e-12), x[2]) <= best) || !(x[1] > 0)) x << ba, bt0, btd;

  PurgingFit out;
  out.A0 = x[0];
  out.t0 = x[1];
  out.td = x[2];
  out.points = static_cast<int>(t.size());
  const double rss = sse(t, y, out.A0, out.t0, out.td);
  out.rms = std::sqrt(rss / static_cast<double>(t.size()));
  Eigen::MatrixXd j(static_cast<Eigen::Index>(t.size()), 3);
  f.jacobian(x, j);
  const Eigen::Matrix3d jtj = j.transpose() * j;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(jtj);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.A0_err = out.t0_err = out.td_err = nan;
  if (lu.isInvertible() && t.size() > 3) {
    const double s2 = rss / static_cast<double>(t.size() - 3);
    const Eigen::Matrix3d cov = lu.inverse() * s2;
    if (cov(0, 0) >= 0 && cov(1, 1) >= 0 && cov(2, 2) >= 0) {
      out.A0_err = std::sqrt(cov(0, 0));
      out.t0_err = std::sqrt(cov(1, 1));
      out.td_err = std::sqrt(cov(2, 2));
      out.covariance_ok = true;
    }
  }
  return out;
}

}  // namespace demix::imaging
