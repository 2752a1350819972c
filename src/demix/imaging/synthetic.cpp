#include "demix/imaging/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

#include "demix/core/error.hpp"
#include "demix/imaging/frames.hpp"
#include "demix/imaging/purging_fit.hpp"

namespace demix::imaging {

namespace fs = std::filesystem;

double SyntheticCell::true_width_mm(double t) const { return purging_law(t, A0, t0, td) * r_outer_mm; }

cv::Mat synth_frame(const SyntheticCell& c, double t, std::mt19937& rng, double* width_mm) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  double dr = c.true_width_mm(t);
  if (dr > 0) dr = std::max(0.0, dr + c.wobble_mm * g(rng));
  if (width_mm) *width_mm = dr;
  // Grain texture: cells of grain_px with a random offset, each one species.
  const double ox = u(rng) * c.grain_px, oy = u(rng) * c.grain_px;
  const int gx = static_cast<int>(c.width / c.grain_px) + 2, gy = static_cast<int>(c.height / c.grain_px) + 2;
  std::vector<unsigned char> bright(static_cast<std::size_t>(gx * gy));
  for (auto& b : bright) b = u(rng) < c.fraction_bright ? 1 : 0;
  const double s = c.px_per_mm();
  cv::Mat img(c.height, c.width, CV_32F);
  for (int y = 0; y < c.height; ++y) {
    for (int x = 0; x < c.width; ++x) {
      const double rx = x - c.cx, ry = y - c.cy, r = std::hypot(rx, ry);
      double v = c.outside;
      if (r < c.rim_px) {
        const double r_mm = r / s;
        const int ix = static_cast<int>((x + ox) / c.grain_px), iy = static_cast<int>((y + oy) / c.grain_px);
        const bool br =
            std::abs(r_mm - c.band_center_mm) < 0.5 * dr || bright[static_cast<std::size_t>(iy * gx + ix)] != 0;
        v = br ? c.bright : c.dark;
      }
      const double light = (1.0 + c.gradient * 0.5 * (rx + 0.5 * ry) / c.rim_px) *
                           (1.0 - c.vignetting * (r / c.rim_px) * (r / c.rim_px));
      img.at<float>(y, x) = static_cast<float>(std::clamp(v * light + c.noise * g(rng), 0.0, 1.0));
    }
  }
  return img;
}

std::vector<double> write_sequence(const SyntheticCell& c, const fs::path& dir, int n, double fps, unsigned seed,
                                   const std::vector<int>& overexposed, const std::vector<int>& occluded) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) throw InputError("cannot create output folder '" + dir.string() + "'");
  if (n < 1 || !(fps > 0)) throw InputError("a synthetic sequence needs at least 1 frame and fps > 0");
  std::mt19937 rng(seed);
  std::vector<double> widths;
  for (int i = 0; i < n; ++i) {
    double w = 0;
    cv::Mat f = synth_frame(c, i / fps, rng, &w);
    widths.push_back(w);
    if (std::find(overexposed.begin(), overexposed.end(), i) != overexposed.end()) f = cv::min(f * 1.9, 1.0);
    if (std::find(occluded.begin(), occluded.end(), i) != occluded.end()) {
      const double a = 0.7;
      cv::circle(f,
                 cv::Point(static_cast<int>(c.cx + c.band_center_mm * c.px_per_mm() * std::cos(a)),
                           static_cast<int>(c.cy + c.band_center_mm * c.px_per_mm() * std::sin(a))),
                 55, cv::Scalar(0.1), cv::FILLED);
    }
    cv::Mat u8;
    f.convertTo(u8, CV_8U, 255.0);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", i);
    write_image_atomic(dir / name, u8);
  }
  return widths;
}

}  // namespace demix::imaging
