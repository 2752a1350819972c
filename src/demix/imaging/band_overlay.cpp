#include "demix/imaging/band_overlay.hpp"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "demix/analysis/shear_band.hpp"
#include "demix/core/error.hpp"

namespace demix::imaging {

double predicted_band_radius_mm(double z_mm, double H_mm, double Rs_mm) {
  if (!(H_mm > 0.0 && H_mm < Rs_mm))
    throw InputError(fmt::format("--fill-height {} mm and --split {} mm: need 0 < H < R_s", H_mm, Rs_mm));
  if (!(z_mm >= 0.0 && z_mm <= H_mm))
    throw InputError(
        fmt::format("--height {} mm: the excavated surface must lie between the base (0) and the fill "
                    "height {} mm",
                    z_mm, H_mm));
  // [2.2] is scale-free in its lengths: solve it in mm.
  return analysis::predicted_band_centre(z_mm, H_mm, Rs_mm);
}

cv::Mat overlay_circle(const cv::Mat& photo, const Camera& camera, double r_mm, const cv::Scalar& bgr, int thickness) {
  check_camera(camera);
  if (!(r_mm > 0.0) || !std::isfinite(r_mm)) throw InputError(fmt::format("circle radius {} mm: must be > 0", r_mm));
  if (thickness < 1) throw InputError(fmt::format("--thickness {}: must be >= 1 px", thickness));
  cv::Mat eight, out;
  if (photo.depth() == CV_32F) {
    photo.convertTo(eight, CV_8U, 255.0);
  } else {
    eight = photo;
  }
  if (eight.channels() == 1) {
    cv::cvtColor(eight, out, cv::COLOR_GRAY2BGR);
  } else {
    out = eight.clone();
  }
  // Sub-pixel centre and radius (OpenCV's shift: 4 fractional bits).
  constexpr int kShift = 4;
  const double f = 1 << kShift;
  cv::circle(out, cv::Point(static_cast<int>(std::lround(camera.cx * f)), static_cast<int>(std::lround(camera.cy * f))),
             static_cast<int>(std::lround(r_mm * camera.px_per_mm * f)), bgr, thickness, cv::LINE_AA, kShift);
  return out;
}

}  // namespace demix::imaging
