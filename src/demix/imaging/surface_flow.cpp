#include "demix/imaging/surface_flow.hpp"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <random>

#include "demix/analysis/shear_band.hpp"
#include "demix/core/error.hpp"

namespace demix::imaging {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// 8-bit copy of a [0, 1] grey frame (what the optical flow takes).
cv::Mat to_8bit(const cv::Mat& f) {
  cv::Mat out;
  f.convertTo(out, CV_8U, 255.0);
  return out;
}

}  // namespace

SurfaceFlow measure_surface_flow(const std::vector<cv::Mat>& frames, const std::vector<double>& times,
                                 const SurfaceFlowOptions& o) {
  if (frames.size() < 2 || times.size() != frames.size())
    throw InputError(fmt::format("surface flow: {} frames; at least two consecutive frames are needed", frames.size()));
  if (!(o.px_per_mm > 0.0)) throw InputError("--px-per-mm must be > 0 (the calibration)");
  if (!(o.r_out_mm > o.r_in_mm) || o.r_in_mm < 0.0) throw InputError("--r-in/--r-out: need 0 <= r-in < r-out, mm");
  if (o.bins < 1) throw InputError(fmt::format("--bins {}: must be >= 1", o.bins));
  if (o.window_px < 5 || o.window_px % 2 == 0)
    throw InputError(fmt::format("--window-px {}: allowed odd sizes >= 5", o.window_px));
  const int w = frames[0].cols, h = frames[0].rows;
  const double r_out_px = o.r_out_mm * o.px_per_mm;
  if (o.cx - r_out_px < 0 || o.cy - r_out_px < 0 || o.cx + r_out_px > w - 1 || o.cy + r_out_px > h - 1) {
    throw InputError(fmt::format("the annulus out to {} mm ({} px) about ({}, {}) px leaves the {} x {} image",
                                 o.r_out_mm, r_out_px, o.cx, o.cy, w, h));
  }
  for (std::size_t k = 1; k < frames.size(); ++k) {
    if (frames[k].cols != w || frames[k].rows != h) throw InputError(fmt::format("frame {} has another size", k));
    if (!(times[k] > times[k - 1])) throw InputError(fmt::format("frame {}: times must increase", k));
  }
  const auto nb = static_cast<std::size_t>(o.bins);
  const double dr = (o.r_out_mm - o.r_in_mm) / o.bins;
  SurfaceFlow s;
  for (std::size_t b = 0; b < nb; ++b) s.r_mm.push_back(o.r_in_mm + (static_cast<double>(b) + 0.5) * dr);
  std::vector<double> sum(nb, 0.0), sum2(nb, 0.0);
  std::vector<int> n_pairs(nb, 0);
  cv::Mat prev = to_8bit(frames[0]);
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const cv::Mat next = to_8bit(frames[k]);
    cv::Mat flow;
    cv::calcOpticalFlowFarneback(prev, next, flow, 0.5, 4, o.window_px, 5, 5, 1.1, 0);
    const double dt = times[k] - times[k - 1];
    std::vector<double> acc(nb, 0.0);
    std::vector<long> cnt(nb, 0);
    for (int y = 0; y < h; ++y) {
      const cv::Point2f* row = flow.ptr<cv::Point2f>(y);
      for (int x = 0; x < w; ++x) {
        // Physical axes: X to the right, Y up (the image's y points down).
        const double X = x - o.cx, Y = o.cy - y, r_px = std::hypot(X, Y), r_mm = r_px / o.px_per_mm;
        if (!(r_mm >= o.r_in_mm && r_mm < o.r_out_mm) || r_px == 0.0) continue;
        const double dX = row[x].x, dY = -row[x].y;
        const double u_theta_px = (-Y * dX + X * dY) / r_px;  // e_θ = (−Y, X)/r
        const auto b = std::min(nb - 1, static_cast<std::size_t>((r_mm - o.r_in_mm) / dr));
        acc[b] += u_theta_px / r_px / dt;  // ω = u_θ / r (px cancel)
        ++cnt[b];
      }
    }
    for (std::size_t b = 0; b < nb; ++b) {
      if (cnt[b] == 0) continue;
      const double m = acc[b] / static_cast<double>(cnt[b]);
      sum[b] += m;
      sum2[b] += m * m;
      ++n_pairs[b];
    }
    prev = next;
    ++s.pairs;
  }
  for (std::size_t b = 0; b < nb; ++b) {
    const double n = n_pairs[b];
    const double mean = n > 0 ? sum[b] / n : kNaN;
    s.omega.push_back(mean);
    s.omega_err.push_back(n > 1 ? std::sqrt(std::max(0.0, sum2[b] / n - mean * mean) / (n - 1)) : kNaN);
    s.u_theta.push_back(mean * s.r_mm[b]);
  }
  if (std::isfinite(o.omega) && o.omega != 0.0) {
    std::vector<double> r_m, y;
    for (std::size_t b = 0; b < nb; ++b) {
      r_m.push_back(s.r_mm[b] * 1e-3);
      y.push_back(s.omega[b] / o.omega);
    }
    const analysis::ShearBandFit f = analysis::fit_shear_band(r_m, y);
    s.converged = f.converged;
    s.reason = f.reason;
    s.Rc_mm = f.Rc * 1e3;
    s.W_mm = f.W * 1e3;
    s.Rc_err_mm = f.Rc_err * 1e3;
    s.W_err_mm = f.W_err * 1e3;
  }
  return s;
}

std::vector<cv::Mat> synth_rotating_surface(int width, int height, double cx, double cy, double rim_px, double Omega,
                                            double Rc_px, double W_px, int frames, double fps, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  // A grain texture: white noise blurred to about 3 px, stretched to [0.1, 0.9].
  cv::Mat tex(height, width, CV_32F);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) tex.at<float>(y, x) = u(rng);
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), 1.5);
  cv::normalize(tex, tex, 0.1, 0.9, cv::NORM_MINMAX);
  std::vector<cv::Mat> out;
  cv::Mat mapx(height, width, CV_32F), mapy(height, width, CV_32F);
  for (int k = 0; k < frames; ++k) {
    const double t = k / fps;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        // The point now at (X, Y) was at angle −ω(r) t from here: sample the texture there.
        const double X = x - cx, Y = cy - y, r = std::hypot(X, Y);
        const double a = -Omega * (0.5 - 0.5 * std::erf((r - Rc_px) / W_px)) * t;
        const double Xs = std::cos(a) * X - std::sin(a) * Y, Ys = std::sin(a) * X + std::cos(a) * Y;
        mapx.at<float>(y, x) = static_cast<float>(cx + Xs);
        mapy.at<float>(y, x) = static_cast<float>(cy - Ys);
      }
    }
    cv::Mat f;
    cv::remap(tex, f, mapx, mapy, cv::INTER_CUBIC, cv::BORDER_REFLECT);
    // Dark outside the rim.
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        if (std::hypot(x - cx, cy - y) > rim_px) f.at<float>(y, x) = 0.05f;
    out.push_back(f);
  }
  return out;
}

}  // namespace demix::imaging
