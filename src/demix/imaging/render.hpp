#pragma once
// Views of simulation snapshots (docs/file-formats.md, `snapshots.h5`): the top view a camera
// above the cell would see (orthographic from +z, x to the right, y up in the image), and vertical
// sections — a cut through a plane x = X0 or y = Y0 (y–z or x–z: the chute and the parallel cell)
// or through the half-plane θ = θ0 about the cell axis (r–z: the circular cells), showing the
// discs in which the spheres meet the plane, or a slab about it seen from its −side.
#include <array>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "demix/analysis/dataset.hpp"
#include "demix/core/enum_names.hpp"

namespace demix::imaging {

/// A camera: where the cell axis falls in the image (px), the scale, and the image size.
struct Camera {
  double cx = 0.0, cy = 0.0;  ///< pixel of the cell axis
  double px_per_mm = 1.0;
  int width = 0, height = 0;
};

/// Reads {"center": [cx, cy], "px_per_mm": s, "width": w, "height": h}; throws InputError.
Camera load_camera(const std::filesystem::path& p);
/// Writes the same layout (atomically).
void save_camera(const std::filesystem::path& p, const Camera& c);
/// Throws InputError unless the camera has a positive scale and size.
void check_camera(const Camera& c);

/// One frame of a run, or of a LAMMPS/LIGGGHTS dump: particles in SI units.
struct Snapshot {
  double time = 0.0;
  std::vector<int> species;
  std::vector<int> motion;                      ///< -1 free, >= 0 prescribed (empty: all free)
  std::vector<double> radius;                   ///< m
  std::vector<std::array<double, 3>> position;  ///< m
};

/// Read access to a `snapshots.h5` file (HDF5 C API). Throws InputError if the file is missing,
/// is not a demix snapshot file, or a frame is malformed.
class SnapshotFile {
 public:
  explicit SnapshotFile(const std::filesystem::path& p);
  ~SnapshotFile();
  SnapshotFile(const SnapshotFile&) = delete;
  SnapshotFile& operator=(const SnapshotFile&) = delete;
  const std::vector<std::string>& frame_names() const { return frames_; }
  const std::vector<std::string>& species_names() const { return species_; }
  Snapshot read(std::size_t i) const;

 private:
  std::filesystem::path path_;
  long long file_ = -1;
  std::vector<std::string> frames_;
  std::vector<std::string> species_;
};

/// What a frame shows.
enum class View {
  top,            ///< from +z: image right = x, up = y (minus the axis)
  section_x,      ///< the plane x = section_at: image right = y, up = z
  section_y,      ///< the plane y = section_at: image right = x, up = z
  section_theta,  ///< the half-plane θ = section_at (degrees) about the axis: right = r, up = z
};

/// The names of the views on the command line (`image render --view`).
inline constexpr std::array<NamedValue<View>, 4> kViewNames{
    {{"top", View::top}, {"x", View::section_x}, {"y", View::section_y}, {"theta", View::section_theta}}};

struct RenderOptions {
  View view = View::top;
  /// Sections: X0 or Y0 in mm (section_x, section_y) or θ0 in degrees (section_theta).
  double section_at = 0.0;
  /// Sections: 0 cuts the plane (each sphere a disc of radius sqrt(R² − d²), d its distance from
  /// the plane); > 0 draws the spheres whose centres lie within thickness/2 of it whole, the
  /// nearest to the viewer (on the plane's −side) in front, mm.
  double thickness_mm = 0.0;
  Camera camera;
  /// Grey level (0–1) per species index; missing entries: evenly spaced from 0.25 to 0.85.
  std::vector<double> grey;
  /// When non-empty, a colour image: BGR colour (0–255) per species index.
  std::vector<std::array<int, 3>> colours;
  bool shading = false;  ///< Lambert shading, light from +z: level × (ambient + (1 − ambient) n_z)
  double ambient = 0.35;
  double background = 0.0;                  ///< grey level where no particle is seen
  double axis_x_mm = 0.0, axis_y_mm = 0.0;  ///< cell axis in simulation coordinates, mm
  double sector_deg = 0.0;                  ///< > 0: the run is a periodic sector of this angle; copies rotated
                                            ///< about the axis fill the full circle
  bool hide_prescribed = false;             ///< leave out glued / wall particles (motion >= 0)
};

/// The grey level used for species s.
double species_grey(const RenderOptions& o, int s, int n_species);

/// Draws one snapshot: each pixel shows the particle whose surface is highest there (z-buffer on
/// z + sqrt(r² − d²)), a pixel being covered when its centre lies within the particle's disc.
/// Returns CV_8UC1 (grey) or CV_8UC3 (colours).
cv::Mat render_top_view(const Snapshot& s, const RenderOptions& o, int n_species);

/// Draws the section of o.view (not top) of one snapshot: the camera's centre pixel is where the
/// in-plane coordinate (y, x or r) and z are 0. Periodic-sector copies (sector_deg) count for a
/// θ section. Returns CV_8UC1 (grey) or CV_8UC3 (colours).
cv::Mat render_section(const Snapshot& s, const RenderOptions& o, int n_species);

/// render_top_view or render_section, as o.view says.
cv::Mat render_view(const Snapshot& s, const RenderOptions& o, int n_species);

/// What the renderer draws of a frame read by the analysis readers (analysis/readers.hpp: our
/// snapshots.h5, a LAMMPS or LIGGGHTS dump): species, radii, positions, prescribed flags.
Snapshot snapshot_of(const analysis::Frame& f);

/// Renders every `every`-th frame of run_dir/snapshots.h5 into out_dir as frame_NNNNNN.png
/// (written atomically), plus frames.txt ("NAME TIME" per line, the list `image analyze --list`
/// reads) and camera.json. Returns the number of frames written.
int render_run(const std::filesystem::path& run_dir, const std::filesystem::path& out_dir, const RenderOptions& o,
               int every = 1);

/// render_run of a snapshots.h5 given by its path. The frames are read one at a time.
int render_snapshots(const std::filesystem::path& snapshots, const std::filesystem::path& out_dir,
                     const RenderOptions& o, int every = 1);

/// The same output from the frames of a data set (e.g. a LAMMPS dump read by
/// analysis::read_lammps_dump): species index s is d.species_names[s]; times are Frame::time.
int render_dataset(const analysis::Dataset& d, const std::filesystem::path& out_dir, const RenderOptions& o,
                   int every = 1);

}  // namespace demix::imaging
