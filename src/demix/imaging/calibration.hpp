#pragma once
// Calibration of a top-view camera: where the cell axis is in the image and how many pixels make a
// millimetre, either given or measured from the container's rim.
#include <opencv2/core.hpp>

namespace demix::imaging {

/// A circle in image coordinates (pixels; x to the right, y down; (0, 0) is the centre of the
/// top-left pixel).
struct Circle {
  double cx = 0.0, cy = 0.0, r = 0.0;
};

/// The container rim found in an image.
struct RimDetection {
  Circle circle;        ///< refined circle
  Circle hough;         ///< first estimate from the Hough transform
  int edge_points = 0;  ///< rim edge points used by the final fit
  double rms_px = 0.0;  ///< RMS distance of those points from the circle
};

/// Finds the container rim: the strongest circular edge (the boundary between the bed and the
/// wall or background) with a radius between min_radius_px and max_radius_px (defaults, when
/// <= 0: 25 % of the smaller image side and 55 % of the larger one). A Hough transform on a
/// blurred copy gives the first estimate; it is refined by locating the steepest radial grey-level
/// step along 720 rays with sub-pixel precision and fitting a circle to those points (geometric
/// least squares, repeated with outliers beyond 3 robust standard deviations removed).
/// Throws InputError if no circle is found.
RimDetection detect_rim(const cv::Mat& grey, double min_radius_px = 0.0, double max_radius_px = 0.0);

/// Geometric least-squares circle through points (Levenberg–Marquardt from the algebraic fit).
Circle fit_circle(const std::vector<cv::Point2d>& pts);

}  // namespace demix::imaging
