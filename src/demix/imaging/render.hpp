#pragma once
// Top views of simulation snapshots (docs/file-formats.md, `snapshots.h5`), drawn as a camera
// above the cell would see them: orthographic from +z, x to the right, y up in the image.
#include <array>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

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

/// One frame of a run: particles in SI units.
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

struct RenderOptions {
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

/// Renders every `every`-th frame of run_dir/snapshots.h5 into out_dir as frame_NNNNNN.png
/// (written atomically), plus frames.txt ("NAME TIME" per line, the list `image analyze --list`
/// reads) and camera.json. Returns the number of frames written.
int render_run(const std::filesystem::path& run_dir, const std::filesystem::path& out_dir, const RenderOptions& o,
               int every = 1);

}  // namespace demix::imaging
