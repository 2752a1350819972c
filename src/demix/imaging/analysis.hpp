#pragma once
// Shear-band purging from a top-view image sequence [SPEC §5]: annulus, θ-averaged radial grey
// profiles, space–time map, purged-zone width Δr(t) from a cutoff, band centre, and the fit of
// Δr/R_o = A_0 (1 − exp(−(t − t_d)/t_0)).
#include <optional>
#include <string>
#include <vector>

#include "demix/imaging/calibration.hpp"
#include "demix/imaging/frames.hpp"
#include "demix/imaging/purging_fit.hpp"

namespace demix::imaging {

/// How uneven lighting is removed before the profiles are taken.
enum class Background {
  reference,  ///< divide every frame by a heavily blurred median of the first frames (default)
  self,       ///< divide every frame by a heavily blurred copy of itself
  none,       ///< use grey levels as read
};

struct AnalysisOptions {
  double r_in_mm = 0.0;     ///< inner radius of the analysed annulus, mm
  double r_out_mm = 0.0;    ///< outer radius of the analysed annulus, mm
  double r_outer_mm = 0.0;  ///< container radius R_o, mm (the rim; Δr is reported over it)
  /// Cell axis in the image, px, and scale; when absent they come from the detected rim
  /// (centre = rim centre, px/mm = rim radius / R_o).
  std::optional<double> center_x, center_y, px_per_mm;
  double bin_mm = 0.0;  ///< radial bin width, mm (<= 0: half a pixel)
  Background background = Background::reference;
  double background_sigma_mm = 10.0;  ///< blur of the background estimate, mm
  int reference_frames = 5;           ///< frames whose median is the reference background
  /// Cutoff: absolute normalised grey level, or a fraction of the way from the mixed baseline to
  /// the purged level (the 97th percentile of the deviations in the space–time map).
  std::optional<double> cutoff_level;
  double cutoff_fraction = 0.5;
  int purged_sign = 0;  ///< +1: purged zone brighter, -1: darker, 0: detect
  /// A frame is bad if its profile or one angular sector departs from its neighbours' by more
  /// than max(factor × the median departure, floor) (normalised grey levels).
  double bad_frame_factor = 6.0;
  double bad_frame_floor = 0.02;
};

struct CalibrationResult {
  double cx = 0.0, cy = 0.0, px_per_mm = 0.0;
  bool from_rim = false;
  std::optional<RimDetection> rim;  ///< present when the rim was detected
};

struct AnalysisResult {
  CalibrationResult calibration;
  int width_px = 0, height_px = 0;
  std::vector<FrameRef> frames;               ///< all frames, in order
  std::vector<bool> used;                     ///< per frame: false if skipped as bad
  std::vector<std::string> skipped;           ///< "file: reason" for each skipped frame
  std::vector<double> radius_mm;              ///< bin centres
  std::vector<std::vector<double>> profiles;  ///< per frame (all frames), normalised grey level per bin
  double baseline = 0.0, purged_level = 0.0, cutoff = 0.0;
  int purged_sign = 1;
  std::vector<double> width_mm;        ///< Δr per frame (NaN for skipped frames)
  std::vector<double> zone_center_mm;  ///< midpoint of the purged zone per frame (NaN if none)
  std::vector<bool> zone_clipped;      ///< the zone reached an edge of the annulus
  double band_center_mm = 0.0;
  PurgingFit fit;
  int frames_used() const;
};

/// Runs the whole analysis on the frames. Throws InputError for an empty sequence, frames that
/// cannot be read or differ in size, an annulus that is empty or leaves the image, or a rim that
/// cannot be found when the calibration is not given.
AnalysisResult analyze_sequence(const std::vector<FrameRef>& frames, const AnalysisOptions& opt);

/// Δr of one profile: the length of the contiguous run of bins around the profile's extreme
/// (in the purged direction `sign`) that passes `cutoff`, with the crossings interpolated linearly
/// between bin centres. Returns 0 if the extreme does not pass. `center` gets the run's midpoint,
/// `clipped` whether the run reaches the first or last bin.
double purged_width(const std::vector<double>& radius, const std::vector<double>& profile, double cutoff, int sign,
                    double& center, bool& clipped);

}  // namespace demix::imaging
