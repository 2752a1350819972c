#pragma once
// The free-surface velocity of the split-bottom experiment from consecutive top-view photographs
// (Fig 2.1c; docs/imaging.md, "Surface velocity"): dense optical flow between each pair of frames
// (Farnebäck's polynomial expansion, OpenCV), its azimuthal part about the cell axis turned into
// an angular velocity ω = u_θ / r, averaged over annuli and over the pairs, and the erf law [2.1]
// ω/Ω = 1/2 − 1/2 erf((r − R_c)/W) fitted to it (the fit of the simulations' ω̄(r), with the same
// verdict).
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "demix/imaging/frames.hpp"

namespace demix::imaging {

struct SurfaceFlowOptions {
  double cx = 0.0, cy = 0.0;  ///< the cell axis in the image, px
  double px_per_mm = 0.0;
  double r_in_mm = 0.0, r_out_mm = 0.0;  ///< the annulus analysed
  int bins = 20;                         ///< annuli between r_in and r_out
  /// The optical flow's averaging window, px (odd, ≥ 5): the velocity is averaged over about this
  /// size, so a band narrower than a few windows is measured broader (docs/imaging.md).
  int window_px = 11;
  /// Ω of the rotating disk, rad/s: ω/Ω and the erf fit need it (NaN: ω only).
  double omega = std::numeric_limits<double>::quiet_NaN();
};

struct SurfaceFlow {
  std::vector<double> r_mm;       ///< annulus centres
  std::vector<double> omega;      ///< rad/s, mean over the pairs (NaN: no pixel)
  std::vector<double> omega_err;  ///< standard error of that mean over the pairs (NaN with one pair)
  std::vector<double> u_theta;    ///< mm/s, ω r
  int pairs = 0;
  /// The [2.1] fit of ω/Ω (r in mm): R_c, W in mm with errors, or converged false and a reason.
  double Rc_mm = std::numeric_limits<double>::quiet_NaN(), W_mm = std::numeric_limits<double>::quiet_NaN();
  double Rc_err_mm = std::numeric_limits<double>::quiet_NaN(), W_err_mm = std::numeric_limits<double>::quiet_NaN();
  bool converged = false;
  std::string reason = "no --omega: no fit";
};

/// Measures the surface velocity of `frames` (grey, CV_32F in [0, 1], all of one size, in time
/// order; consecutive pairs at their times' difference). InputError for fewer than two frames,
/// frames of different sizes, non-increasing times or an annulus outside the image.
SurfaceFlow measure_surface_flow(const std::vector<cv::Mat>& frames, const std::vector<double>& times,
                                 const SurfaceFlowOptions& o);

/// A synthetic sequence for checking the measurement: a random grain texture inside the rim,
/// turned at ω(r) = Ω (1/2 − 1/2 erf((r − R_c)/W)) about (cx, cy) (r in px), frame k at t = k/fps.
std::vector<cv::Mat> synth_rotating_surface(int width, int height, double cx, double cy, double rim_px, double Omega,
                                            double Rc_px, double W_px, int frames, double fps, unsigned seed);

}  // namespace demix::imaging
