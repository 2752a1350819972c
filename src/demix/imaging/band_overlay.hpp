#pragma once
// The shear band predicted by [2.2] drawn over a photograph of an excavated surface (Fig 2.3k–m;
// docs/imaging.md, "Excavation photographs"): the cell is emptied down to a height z above the
// base and photographed from above; Unger's prediction puts the band centre at R_c(z), solved from
//   z = H − R_c [1 − (R_s/R_c)(1 − (H/R_s)^{5/2})]^{2/5}
// (analysis/shear_band.hpp), which the overlay draws as a circle about the calibrated cell axis.
#include <opencv2/core.hpp>

#include "demix/imaging/render.hpp"

namespace demix::imaging {

/// R_c(z) of [2.2] in mm for a surface at height z above the base of a fill of height H with the
/// split at R_s (all mm). InputError unless 0 ≤ z ≤ H < R_s.
double predicted_band_radius_mm(double z_mm, double H_mm, double Rs_mm);

/// A colour copy of `photo` (grey CV_32F in [0, 1], or 8-bit grey or BGR) with a circle of radius
/// r_mm about the camera's centre, `thickness` px wide, in `bgr`.
cv::Mat overlay_circle(const cv::Mat& photo, const Camera& camera, double r_mm, const cv::Scalar& bgr, int thickness);

}  // namespace demix::imaging
