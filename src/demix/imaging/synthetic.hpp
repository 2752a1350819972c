#pragma once
// Synthetic top-view sequences with a known purging law: for testing the analysis end to end
// (`demix image synth`, the test suite, the worked example of docs/imaging.md).
#include <filesystem>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

namespace demix::imaging {

/// A synthetic split-bottom experiment seen from above: a grain texture of two species inside
/// the rim, a purged zone of the bright species centred at band_center_mm whose width follows
/// Δr = R_o A0 (1 − exp(−(t − td)/t0)) (plus a per-frame random wobble), uneven lighting
/// (a linear gradient and vignetting) and Gaussian pixel noise; dark outside the rim.
struct SyntheticCell {
  int width = 400, height = 400;
  double cx = 203.4, cy = 196.7;  ///< cell axis, px
  double rim_px = 180.0;          ///< rim radius, px (the container radius R_o)
  double r_outer_mm = 145.0;
  double band_center_mm = 115.6;
  double A0 = 0.12, t0 = 9.0, td = 6.0;
  double dark = 0.30, bright = 0.70;  ///< species grey levels (the zone is purged of the dark one)
  double outside = 0.05;              ///< beyond the rim
  double fraction_bright = 0.5;       ///< in the mixed state
  double grain_px = 3.0;
  double gradient = 0.35;    ///< relative brightness change across the rim diameter
  double vignetting = 0.25;  ///< relative darkening at the rim
  double noise = 0.03;       ///< pixel noise, grey-level standard deviation
  double wobble_mm = 0.3;    ///< per-frame random change of the zone width, mm
  double px_per_mm() const { return rim_px / r_outer_mm; }
  double true_width_mm(double t) const;
};

/// One frame at time t as a CV_32F image in [0, 1]; `width_mm` gets the zone width drawn.
cv::Mat synth_frame(const SyntheticCell& c, double t, std::mt19937& rng, double* width_mm = nullptr);

/// Writes `n` frames at `fps` into dir as frame_NNN.png (8 bit, written atomically). Frames listed in `overexposed`
/// are brightened ×1.9 (clipped); those in `occluded` have a dark object over part of the band.
/// Returns the zone widths drawn (mm).
std::vector<double> write_sequence(const SyntheticCell& c, const std::filesystem::path& dir, int n, double fps,
                                   unsigned seed, const std::vector<int>& overexposed = {},
                                   const std::vector<int>& occluded = {});

}  // namespace demix::imaging
