#include "demix/analysis/profile_fits.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "demix/analysis/fit_json.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"
#include "demix/fit/least_squares.hpp"  // Eigen, included as the fits include it
#include "demix/fit/report.hpp"

namespace demix::analysis {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Linear least squares y ≈ Σ_a c_a basis_a (columns of B); the coefficients and the RSS (∞ when
/// the basis is degenerate or the numbers are not finite).
std::pair<Eigen::VectorXd, double> linear_fit(const Eigen::MatrixXd& B, const Eigen::VectorXd& y) {
  const Eigen::VectorXd c = B.colPivHouseholderQr().solve(y);
  const double rss = (B * c - y).squaredNorm();
  return {c, std::isfinite(rss) && c.allFinite() ? rss : kInf};
}

Eigen::VectorXd as_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

double largest(const std::vector<double>& s) { return s.empty() ? 0.0 : *std::max_element(s.begin(), s.end()); }

std::vector<double> distances(const std::vector<double>& x, double x0) {
  std::vector<double> s(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) s[k] = std::fabs(x[k] - x0);
  return s;
}

/// Rates B = ±(0.05 … 40)/S, log-spaced, and 0 (S: the largest distance): the start grid.
std::vector<double> rate_grid(double S) {
  std::vector<double> rates{0.0};
  if (!(S > 0.0)) return rates;
  for (int k = 0; k <= 40; ++k) {
    const double b = 0.05 * std::pow(800.0, k / 40.0) / S;
    rates.push_back(b);
    rates.push_back(-b);
  }
  return rates;
}

/// The wall-layering form and its gradient (f_inf, a, lambda, b, xi, p, delta) at distance d.
double layering(double d, const std::vector<double>& q, double* g) {
  const double ea = std::exp(-d / q[2]), eo = std::exp(-d / q[4]);
  const double phase = 2.0 * std::numbers::pi * d / q[5] + q[6];
  const double c = std::cos(phase), sn = std::sin(phase);
  if (g) {
    g[0] = 1.0;
    g[1] = ea;
    g[2] = q[1] * ea * d / (q[2] * q[2]);
    g[3] = eo * c;
    g[4] = q[3] * eo * c * d / (q[4] * q[4]);
    g[5] = q[3] * eo * sn * 2.0 * std::numbers::pi * d / (q[5] * q[5]);
    g[6] = -q[3] * eo * sn;
  }
  return q[0] + q[1] * ea + q[3] * eo * c;
}

}  // namespace

std::string profile_model_formula(ProfileModel m) {
  switch (m) {
    case ProfileModel::exp:
      return "A*exp(B*|x-x0|)";
    case ProfileModel::offset_exp:
      return "C - A*exp(B*|x-x0|)";
    case ProfileModel::proportional:
      return "B*x";
    case ProfileModel::wall_layering:
      return "f_inf + a*exp(-d/lambda) + b*exp(-d/xi)*cos(2*pi*d/p + delta), d = |x-x_wall|";
  }
  return "";
}

CurveFit fit_exp_abs(const std::vector<double>& x, const std::vector<double>& y, double x0) {
  const std::vector<double> s = distances(x, x0);
  const Eigen::VectorXd Y = as_vector(y);
  std::vector<double> start{1.0, 0.0};
  double best = kInf;
  if (std::all_of(y.begin(), y.end(), [](double v) { return v > 0.0; })) {
    // ln y = ln A + B s: a straight line.
    Eigen::MatrixXd B(static_cast<Eigen::Index>(s.size()), 2);
    Eigen::VectorXd L(B.rows());
    for (Eigen::Index k = 0; k < B.rows(); ++k) {
      B(k, 0) = 1.0;
      B(k, 1) = s[static_cast<std::size_t>(k)];
      L(k) = std::log(y[static_cast<std::size_t>(k)]);
    }
    const auto [c, rss] = linear_fit(B, L);
    if (std::isfinite(rss)) {
      start = {std::exp(c(0)), c(1)};
      best = 0.0;
    }
  }
  if (!std::isfinite(best)) {
    for (const double rate : rate_grid(largest(s))) {
      Eigen::MatrixXd E(Y.size(), 1);
      for (Eigen::Index k = 0; k < Y.size(); ++k) E(k, 0) = std::exp(rate * s[static_cast<std::size_t>(k)]);
      const auto [c, rss] = linear_fit(E, Y);
      if (rss < best) {
        best = rss;
        start = {c(0), rate};
      }
    }
  }
  const CurveModel model = [x0](double t, const std::vector<double>& p, double* g) {
    const double d = std::fabs(t - x0), e = std::exp(p[1] * d);
    if (g) {
      g[0] = e;
      g[1] = p[0] * d * e;
    }
    return p[0] * e;
  };
  CurveFit f = fit_curve(x, y, model, start, {"A", "B"});
  conclude(f);
  return f;
}

CurveFit fit_offset_exp_abs(const std::vector<double>& x, const std::vector<double>& y, double x0) {
  const std::vector<double> s = distances(x, x0);
  const Eigen::VectorXd Y = as_vector(y);
  std::vector<double> start{0.0, 0.0, 0.0};
  double best = kInf;
  for (const double rate : rate_grid(largest(s))) {
    if (rate == 0.0) continue;  // 1 and e^{0} are the same column
    Eigen::MatrixXd E(Y.size(), 2);
    for (Eigen::Index k = 0; k < Y.size(); ++k) {
      E(k, 0) = 1.0;
      E(k, 1) = -std::exp(rate * s[static_cast<std::size_t>(k)]);
    }
    const auto [c, rss] = linear_fit(E, Y);
    if (rss < best) {
      best = rss;
      start = {c(0), c(1), rate};
    }
  }
  const CurveModel model = [x0](double t, const std::vector<double>& p, double* g) {
    const double d = std::fabs(t - x0), e = std::exp(p[2] * d);
    if (g) {
      g[0] = 1.0;
      g[1] = -e;
      g[2] = -p[1] * d * e;
    }
    return p[0] - p[1] * e;
  };
  CurveFit f = fit_curve(x, y, model, start, {"C", "A", "B"});
  conclude(f);
  return f;
}

CurveFit fit_proportional(const std::vector<double>& x, const std::vector<double>& y) {
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += x[k] * y[k];
    sxx += x[k] * x[k];
  }
  const CurveModel model = [](double t, const std::vector<double>& p, double* g) {
    if (g) g[0] = t;
    return p[0] * t;
  };
  CurveFit f = fit_curve(x, y, model, {sxx > 0.0 ? sxy / sxx : 0.0}, {"B"});
  conclude(f);
  return f;
}

CurveFit fit_wall_layering(const std::vector<double>& x, const std::vector<double>& y, double x_wall, double period) {
  if (!(period > 0.0))
    throw InputError(fmt::format("--period {}: must be > 0 (the expected layer spacing, m)", period));
  const std::vector<double> d = distances(x, x_wall);
  const Eigen::VectorXd Y = as_vector(y);
  // Start: a grid over (λ, ξ, p, δ) with f_inf, a, b by linear least squares at each point.
  std::vector<double> start{0.0, 0.0, period, 0.0, period, period, 0.0};
  double best = kInf;
  Eigen::MatrixXd E(Y.size(), 3);
  for (const double pf : {0.8, 0.9, 1.0, 1.1, 1.25})
    for (const double lf : {0.25, 0.5, 1.0, 2.0})
      for (const double xf : {0.5, 1.0, 2.0, 4.0})
        for (int k = 0; k < 8; ++k) {
          const double p = pf * period, lambda = lf * period, xi = xf * period,
                       delta = 2.0 * std::numbers::pi * k / 8.0;
          for (Eigen::Index r = 0; r < Y.size(); ++r) {
            const double dr = d[static_cast<std::size_t>(r)];
            E(r, 0) = 1.0;
            E(r, 1) = std::exp(-dr / lambda);
            E(r, 2) = std::exp(-dr / xi) * std::cos(2.0 * std::numbers::pi * dr / p + delta);
          }
          const auto [c, rss] = linear_fit(E, Y);
          if (rss < best) {
            best = rss;
            start = {c(0), c(1), lambda, c(2), xi, p, delta};
          }
        }
  const CurveModel model = [x_wall](double t, const std::vector<double>& q, double* g) {
    return layering(std::fabs(t - x_wall), q, g);
  };
  CurveFit f = fit_curve(x, y, model, start, {"f_inf", "a", "lambda", "b", "xi", "p", "delta"});
  // One form of each profile: b ≥ 0 (b cos(φ) = −b cos(φ + π)) and δ in (−π, π].
  if (f.raw_values[3] < 0.0) {
    f.raw_values[3] = -f.raw_values[3];
    f.raw_values[6] += std::numbers::pi;
    for (std::size_t k = 0; k < f.covariance.size(); ++k) {
      if (k == 3) continue;
      f.covariance[3][k] = -f.covariance[3][k];
      f.covariance[k][3] = -f.covariance[k][3];
    }
  }
  f.raw_values[6] = std::remainder(f.raw_values[6], 2.0 * std::numbers::pi);
  // What the data can resolve: decay lengths and a period that are positive and determined, a
  // period between two point spacings and the distance the profile covers.
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  double spacing = kInf;
  for (std::size_t k = 1; k < sorted.size(); ++k) {
    if (sorted[k] > sorted[k - 1]) spacing = std::min(spacing, sorted[k] - sorted[k - 1]);
  }
  const double span = sorted.back() - sorted.front();
  for (const std::size_t a : {std::size_t{2}, std::size_t{4}, std::size_t{5}}) {
    fit::check_positive(f.verdict, f.names[a], f.raw_values[a], "a length");
    fit::check_determined(f.verdict, f.names[a], f.raw_values[a], f.raw_errors[a]);
  }
  fit::check_range(f.verdict, "p", f.raw_values[5], 2.0 * spacing, span, "the periods the profile resolves");
  conclude(f);
  return f;
}

std::string profile_fit_command(const ProfileFitArgs& a) {
  const ProfileModel m = parse_name(kProfileModelNames, "--model", a.model);
  if (a.input.empty()) throw InputError("profile-fit: CSV is required (a profile table of demix analyze)");
  if (a.y.empty()) throw InputError("--y COLUMN is required: the column to fit");
  if (a.out.empty()) throw InputError("--out FILE is required (the fit JSON)");
  if (!a.range.empty() && (a.range.size() != 2 || !(a.range[1] > a.range[0])))
    throw InputError("--range LO HI: needs two numbers with LO < HI");
  if (m == ProfileModel::wall_layering && !(a.period > 0.0))
    throw InputError(
        fmt::format("--model wall_layering needs --period P > 0 (the expected layer spacing, m), got {}", a.period));
  const CsvTable t = CsvTable::read(a.input);
  const std::vector<double>& xs = t.column(a.x);
  const std::vector<double>& ys = t.column(a.y);
  const std::vector<double>* minus = a.minus.empty() ? nullptr : &t.column(a.minus);
  std::vector<double> x, y;
  int skipped = 0;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const double yv = minus ? ys[k] - (*minus)[k] : ys[k];
    if (!a.range.empty() && !(xs[k] >= a.range[0] && xs[k] <= a.range[1])) continue;
    if (!std::isfinite(xs[k]) || !std::isfinite(yv)) {
      ++skipped;
      continue;
    }
    x.push_back(xs[k]);
    y.push_back(yv);
  }
  const std::size_t params = m == ProfileModel::exp            ? 2
                             : m == ProfileModel::offset_exp   ? 3
                             : m == ProfileModel::proportional ? 1
                                                               : 7;
  if (x.size() <= params) {
    throw InputError(fmt::format(
        "{}: {} rows with finite {} and {}{} (of {}; {} skipped as nan); the {} fit needs "
        "more than {}",
        a.input, x.size(), a.x, a.y, a.minus.empty() ? "" : " - " + a.minus, t.rows(), skipped, a.model, params));
  }
  CurveFit f;
  switch (m) {
    case ProfileModel::exp:
      f = fit_exp_abs(x, y, a.center);
      break;
    case ProfileModel::offset_exp:
      f = fit_offset_exp_abs(x, y, a.center);
      break;
    case ProfileModel::proportional:
      f = fit_proportional(x, y);
      break;
    case ProfileModel::wall_layering:
      f = fit_wall_layering(x, y, a.center, a.period);
      break;
  }
  nlohmann::json j = curve_fit_json(f);
  j["model"] = a.model;
  j["formula"] = profile_model_formula(m);
  j["input"] = a.input;
  j["x"] = a.x;
  j["y"] = a.minus.empty() ? a.y : a.y + " - " + a.minus;
  j["center"] = a.center;
  if (m == ProfileModel::wall_layering) j["period_guess"] = a.period;
  j["skipped_rows"] = skipped;
  if (!a.range.empty()) j["range"] = a.range;
  write_file_atomically(a.out, j.dump(2) + "\n");
  if (!a.curve.empty()) {
    // The model at the raw optimum (beside the data), so that a non-result can still be looked at.
    NumericTable c;
    c.head = {"x", "y", "y_fit", "residual"};
    for (std::size_t k = 0; k < x.size(); ++k) {
      double yf = 0.0;
      const std::vector<double>& p = f.raw_values;
      switch (m) {
        case ProfileModel::exp:
          yf = p[0] * std::exp(p[1] * std::fabs(x[k] - a.center));
          break;
        case ProfileModel::offset_exp:
          yf = p[0] - p[1] * std::exp(p[2] * std::fabs(x[k] - a.center));
          break;
        case ProfileModel::proportional:
          yf = p[0] * x[k];
          break;
        case ProfileModel::wall_layering:
          yf = layering(std::fabs(x[k] - a.center), p, nullptr);
          break;
      }
      c.rows.push_back({x[k], y[k], yf, y[k] - yf});
    }
    write_file_atomically(a.curve, table_csv_text(c));
  }
  if (!f.converged) fit::warn_not_a_result(fmt::format("profile-fit {} of {}", a.model, a.y), f.reason);
  std::string values;
  for (std::size_t k = 0; k < f.names.size(); ++k) {
    values += fmt::format("{}{} = {:.6g} ± {:.3g}", k ? ", " : "", f.names[k], f.values[k], f.errors[k]);
  }
  return fmt::format("profile-fit: {} of {} over {} points: {} → {}", a.model, j["y"].get<std::string>(), x.size(),
                     values, a.out);
}

}  // namespace demix::analysis
