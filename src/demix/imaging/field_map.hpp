#pragma once
// A map of a 2-D field from a `demix analyze --grid` table (docs/imaging.md, "Field maps"): every
// cell filled with the grey level of a scalar column (e.g. the large species' concentration
// phi_3mm on an r–z grid), and an arrow per cell for a vector of two columns (e.g. the in-plane
// velocity (v_mix, w_mix) = (ū_r, ū_z)): the convection roll of the circular cell over its
// concentration map (Figs 4.5, 4.13), or the y–z map of the parallel cell and the chute.
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace demix::imaging {

struct FieldMapOptions {
  std::string x = "r_center", y = "z_center";  ///< the columns of the cell centres (right, up)
  std::string value;                           ///< the scalar shown as grey (required)
  std::string u, v;                            ///< the vector's components along x and y (both or none)
  int cell_px = 24;                            ///< pixels per cell side
  /// The values mapped to black and white; NaN: the column's smallest and largest finite values.
  double value_lo = std::numeric_limits<double>::quiet_NaN(), value_hi = std::numeric_limits<double>::quiet_NaN();
  /// Arrow length per unit of the vector, px per (unit of u); 0: the longest arrow fills 0.9 cells.
  double arrow_px_per_unit = 0.0;
};

/// What was drawn: the image (CV_8UC3: grey cells, red arrows, mid-grey where the value is nan)
/// and the scales, for the legend.
struct FieldMap {
  cv::Mat image;
  int nx = 0, ny = 0;
  double value_lo = 0.0, value_hi = 0.0;
  double arrow_px_per_unit = 0.0;  ///< 0 when there are no arrows
  double largest_vector = 0.0;     ///< |(u, v)| of the longest arrow
};

/// Draws the map of the CSV table at `csv`. The cells must form a full regular grid (each x with
/// each y once); InputError naming the file otherwise, or for a missing column.
FieldMap draw_field_map(const std::filesystem::path& csv, const FieldMapOptions& o);

}  // namespace demix::imaging
