#include "demix/imaging/calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "demix/core/error.hpp"
#include "demix/fit/least_squares.hpp"

namespace demix::imaging {

namespace {

// Residuals d_i = |p_i - c| - r of the points pts at x = (cx, cy, r), and their Jacobian.
void circle_residuals(const std::vector<cv::Point2d>& pts, const Eigen::VectorXd& x, Eigen::VectorXd& f) {
  for (std::size_t i = 0; i < pts.size(); ++i)
    f[static_cast<Eigen::Index>(i)] = std::hypot(pts[i].x - x[0], pts[i].y - x[1]) - x[2];
}

void circle_jacobian(const std::vector<cv::Point2d>& pts, const Eigen::VectorXd& x, Eigen::MatrixXd& j) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double dx = pts[i].x - x[0], dy = pts[i].y - x[1];
    const double d = std::max(std::hypot(dx, dy), 1e-12);
    const auto k = static_cast<Eigen::Index>(i);
    j(k, 0) = -dx / d;
    j(k, 1) = -dy / d;
    j(k, 2) = -1.0;
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Bilinear sample of a CV_32F image; false outside.
bool sample(const cv::Mat& img, double x, double y, double& v) {
  if (x < 0.0 || y < 0.0 || x > img.cols - 1.0 || y > img.rows - 1.0) return false;
  const int x0 = std::min(static_cast<int>(x), img.cols - 2), y0 = std::min(static_cast<int>(y), img.rows - 2);
  const double fx = x - x0, fy = y - y0;
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y0 + 1);
  v = (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
  return true;
}

// Along rays from c, the radius in [c.r - w, c.r + w] of the steepest grey-level step (sub-pixel,
// by a parabola through the derivative's peak). Only steps of the sign that dominates are kept.
std::vector<cv::Point2d> rim_points(const cv::Mat& smooth, const Circle& c, double w) {
  constexpr int kRays = 720;
  const double step = 0.25;
  const int n = static_cast<int>(2 * w / step) + 1;
  std::vector<double> prof(static_cast<std::size_t>(n));
  struct Hit {
    double r, g;
    double ux, uy;
  };
  std::vector<Hit> hits;
  for (int k = 0; k < kRays; ++k) {
    const double th = 2.0 * std::numbers::pi * k / kRays;
    const double ux = std::cos(th), uy = std::sin(th);
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
      const double r = c.r - w + i * step;
      ok = sample(smooth, c.cx + r * ux, c.cy + r * uy, prof[static_cast<std::size_t>(i)]);
    }
    if (!ok) continue;
    int best = -1;
    double gbest = 0.0;
    for (int i = 1; i + 1 < n; ++i) {
      const double g = prof[static_cast<std::size_t>(i + 1)] - prof[static_cast<std::size_t>(i - 1)];
      if (std::abs(g) > std::abs(gbest)) {
        gbest = g;
        best = i;
      }
    }
    if (best < 2 || best > n - 3) continue;
    auto grad = [&](int i) {
      return std::abs(prof[static_cast<std::size_t>(i + 1)] - prof[static_cast<std::size_t>(i - 1)]);
    };
    const double gm = grad(best - 1), g0 = grad(best), gp = grad(best + 1);
    const double den = gm - 2 * g0 + gp;
    const double off = den < 0 ? 0.5 * (gm - gp) / den : 0.0;
    hits.push_back({c.r - w + (best + std::clamp(off, -0.5, 0.5)) * step, gbest, ux, uy});
  }
  int pos = 0;
  for (const Hit& h : hits) pos += h.g > 0 ? 1 : -1;
  std::vector<cv::Point2d> pts;
  for (const Hit& h : hits) {
    if ((h.g > 0) == (pos > 0)) pts.emplace_back(c.cx + h.r * h.ux, c.cy + h.r * h.uy);
  }
  return pts;
}

}  // namespace

Circle fit_circle(const std::vector<cv::Point2d>& pts) {
  if (pts.size() < 3) throw InputError("a circle fit needs at least 3 points");
  // Algebraic (Kåsa) fit: x² + y² + D x + E y + F = 0, least squares.
  Eigen::MatrixXd a(static_cast<Eigen::Index>(pts.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    a(k, 0) = pts[i].x;
    a(k, 1) = pts[i].y;
    a(k, 2) = 1.0;
    b[k] = -(pts[i].x * pts[i].x + pts[i].y * pts[i].y);
  }
  const Eigen::Vector3d s = a.colPivHouseholderQr().solve(b);
  Eigen::VectorXd x(3);
  x[0] = -0.5 * s[0];
  x[1] = -0.5 * s[1];
  x[2] = std::sqrt(std::max(x[0] * x[0] + x[1] * x[1] - s[2], 0.0));
  // The geometric fit by the project's Levenberg–Marquardt (fit/least_squares.hpp) with MINPACK's
  // default tolerances (sqrt of the machine epsilon, 400 evaluations).
  fit::Problem problem;
  problem.parameters = 3;
  problem.residuals = static_cast<int>(pts.size());
  problem.residual = [&pts](const Eigen::VectorXd& v, Eigen::VectorXd& f) {
    circle_residuals(pts, v, f);
    return true;
  };
  problem.jacobian = [&pts](const Eigen::VectorXd& v, Eigen::MatrixXd& j) {
    circle_jacobian(pts, v, j);
    return true;
  };
  const double tol = std::sqrt(std::numeric_limits<double>::epsilon());
  x = fit::minimize(problem, x, {tol, tol, 400}).x;
  return {x[0], x[1], x[2]};
}

RimDetection detect_rim(const cv::Mat& grey, double min_radius_px, double max_radius_px) {
  if (grey.empty() || grey.type() != CV_32F) throw InputError("rim detection needs a grey (CV_32F) image");
  const int small = std::min(grey.cols, grey.rows), large = std::max(grey.cols, grey.rows);
  if (min_radius_px <= 0) min_radius_px = 0.25 * small;
  if (max_radius_px <= 0) max_radius_px = 0.55 * large;
  if (!(max_radius_px > min_radius_px)) {
    throw InputError("rim search range is empty: min radius " + std::to_string(min_radius_px) + " px >= max radius " +
                     std::to_string(max_radius_px) + " px");
  }
  // Blur away the grain texture, stretch to 8 bit for the Hough transform.
  const double sigma = std::max(1.5, small / 200.0);
  cv::Mat smooth;
  cv::GaussianBlur(grey, smooth, cv::Size(0, 0), sigma);
  double lo = 0, hi = 1;
  cv::minMaxLoc(smooth, &lo, &hi);
  cv::Mat u8;
  smooth.convertTo(u8, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -255.0 * lo / (hi - lo) : 0.0);
  std::vector<cv::Vec3f> circles;
  cv::HoughCircles(u8, circles, cv::HOUGH_GRADIENT, 1.0, small, 100.0, 30.0, static_cast<int>(min_radius_px),
                   static_cast<int>(std::ceil(max_radius_px)));
  if (circles.empty()) {
    throw InputError("no container rim found in the first frame (radius " + std::to_string(min_radius_px) + "–" +
                     std::to_string(max_radius_px) +
                     " px); give the calibration with --center CX CY and --px-per-mm S");
  }
  RimDetection out;
  out.hough = {circles[0][0], circles[0][1], circles[0][2]};
  Circle c = out.hough;
  double w = std::max(6.0, 0.04 * c.r);
  std::vector<cv::Point2d> pts;
  for (int pass = 0; pass < 4; ++pass) {
    pts = rim_points(smooth, c, w);
    if (pts.size() < 20) {
      throw InputError("the container rim is not visible all round (only " + std::to_string(pts.size()) +
                       " edge points); give the calibration with --center CX CY and --px-per-mm S");
    }
    // Drop outliers (texture, glare) beyond 3 robust standard deviations, then fit.
    Circle fit = fit_circle(pts);
    std::vector<double> d(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) d[i] = std::hypot(pts[i].x - fit.cx, pts[i].y - fit.cy) - fit.r;
    const double med = median(d);
    std::vector<double> ad(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) ad[i] = std::abs(d[i] - med);
    const double mad = std::max(1.4826 * median(ad), 0.05);
    std::vector<cv::Point2d> kept;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (std::abs(d[i] - med) <= 3.0 * mad) kept.push_back(pts[i]);
    }
    if (kept.size() >= 20) {
      pts = std::move(kept);
      fit = fit_circle(pts);
    }
    c = fit;
    w = std::max(3.0, 0.5 * w);
  }
  double ss = 0;
  for (const cv::Point2d& p : pts) {
    const double d = std::hypot(p.x - c.cx, p.y - c.cy) - c.r;
    ss += d * d;
  }
  out.circle = c;
  out.edge_points = static_cast<int>(pts.size());
  out.rms_px = std::sqrt(ss / static_cast<double>(pts.size()));
  return out;
}

}  // namespace demix::imaging
