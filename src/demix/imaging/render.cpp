#include "demix/imaging/render.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"
#include "demix/hdf5/hdf5_util.hpp"
#include "demix/imaging/frames.hpp"

namespace demix::imaging {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Camera

void check_camera(const Camera& c) {
  if (!(c.px_per_mm > 0) || !std::isfinite(c.px_per_mm)) {
    throw InputError("camera scale px_per_mm must be > 0, got " + std::to_string(c.px_per_mm));
  }
  if (c.width < 1 || c.height < 1 || c.width > 20000 || c.height > 20000) {
    throw InputError("camera image size must be 1–20000 px each way, got " + std::to_string(c.width) + "x" +
                     std::to_string(c.height));
  }
  if (!std::isfinite(c.cx) || !std::isfinite(c.cy)) throw InputError("camera centre must be finite");
}

Camera load_camera(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw InputError("cannot open camera file '" + p.string() + "'");
  Camera c;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    c.cx = j.at("center").at(0).get<double>();
    c.cy = j.at("center").at(1).get<double>();
    c.px_per_mm = j.at("px_per_mm").get<double>();
    c.width = j.at("width").get<int>();
    c.height = j.at("height").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError("camera file '" + p.string() +
                     "' must hold {\"center\": [cx, cy], \"px_per_mm\": s, \"width\": w, \"height\": h}: " + e.what());
  }
  check_camera(c);
  return c;
}

void save_camera(const fs::path& p, const Camera& c) {
  const nlohmann::json j = {
      {"center", {c.cx, c.cy}}, {"px_per_mm", c.px_per_mm}, {"width", c.width}, {"height", c.height}};
  write_file_atomically(p, j.dump(2) + '\n');
}

// ---------------------------------------------------------------------------------------------
// snapshots.h5

namespace {

hid_t as_hid(long long v) { return static_cast<hid_t>(v); }

}  // namespace

SnapshotFile::SnapshotFile(const fs::path& p) : path_(p) {
  const hdf5::QuietErrors quiet;  // errors become InputError, not HDF5 stack dumps
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) throw InputError("snapshot file '" + p.string() + "' does not exist");
  if (H5Fis_hdf5(p.string().c_str()) <= 0) throw InputError("'" + p.string() + "' is not an HDF5 file");
  const hid_t f = H5Fopen(p.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError("cannot open snapshot file '" + p.string() + "'");
  file_ = static_cast<long long>(f);
  const std::string format = hdf5::read_string_attribute(f, "format");
  if (format != "demix-snapshots") {
    H5Fclose(f);
    throw InputError("'" + p.string() + "' is not a demix snapshot file (root attribute format = '" + format +
                     "', expected 'demix-snapshots')");
  }
  species_ = hdf5::read_strings(f, "species_names").values;  // optional: names only label the species
  if (H5Lexists(f, "frames", H5P_DEFAULT) > 0) {
    const hdf5::Handle g(H5Gopen2(f, "frames", H5P_DEFAULT), H5Gclose);
    if (g.valid()) frames_ = hdf5::link_names(g.id());
  }
  std::sort(frames_.begin(), frames_.end());
  if (frames_.empty()) {
    H5Fclose(f);
    throw InputError("snapshot file '" + p.string() + "' holds no frame (group /frames is empty or missing)");
  }
}

SnapshotFile::~SnapshotFile() {
  if (file_ >= 0) H5Fclose(as_hid(file_));
}

Snapshot SnapshotFile::read(std::size_t i) const {
  const hdf5::QuietErrors quiet;
  const std::string where = path_.string() + " frame " + frames_.at(i);
  const hdf5::Handle g(H5Gopen2(as_hid(file_), ("frames/" + frames_[i]).c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw InputError(where + ": cannot open the frame group");
  Snapshot s;
  if (H5Aexists(g.id(), "time") <= 0) throw InputError(where + ": attribute 'time' is missing");
  {
    const hdf5::Handle a(H5Aopen(g.id(), "time", H5P_DEFAULT), H5Aclose);
    if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &s.time) < 0) throw InputError(where + ": cannot read attribute 'time'");
  }
  const std::size_t n_sp = hdf5::read_rows(g.id(), where, "species", H5T_NATIVE_INT, 1, s.species);
  const std::size_t n_r = hdf5::read_rows(g.id(), where, "radius", H5T_NATIVE_DOUBLE, 1, s.radius);
  std::vector<double> pos;
  const std::size_t n_x = hdf5::read_rows(g.id(), where, "position", H5T_NATIVE_DOUBLE, 3, pos);
  std::size_t n_m = 0;
  if (H5Lexists(g.id(), "motion", H5P_DEFAULT) > 0) {
    n_m = hdf5::read_rows(g.id(), where, "motion", H5T_NATIVE_INT, 1, s.motion);
  }
  if (n_r != n_sp || n_x != n_sp || (!s.motion.empty() && n_m != n_sp)) {
    throw InputError(where + ": datasets species, radius, position (and motion) differ in length");
  }
  s.position.resize(n_sp);
  for (std::size_t k = 0; k < n_sp; ++k) s.position[k] = {pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]};
  return s;
}

// ---------------------------------------------------------------------------------------------
// Rendering

double species_grey(const RenderOptions& o, int s, int n_species) {
  if (s >= 0 && static_cast<std::size_t>(s) < o.grey.size()) return o.grey[static_cast<std::size_t>(s)];
  if (n_species <= 1) return 0.85;
  return 0.25 + 0.6 * s / (n_species - 1);
}

namespace {

/// Pixel (x, y) in the species' colour (or grey level) times the shade.
void paint(cv::Mat& out, int x, int y, bool colour, const std::array<int, 3>& bgr, double level, double shade) {
  if (colour) {
    cv::Vec3b& v = out.at<cv::Vec3b>(y, x);
    for (int ch = 0; ch < 3; ++ch) {
      v[ch] = static_cast<unsigned char>(std::clamp(std::lround(bgr[static_cast<std::size_t>(ch)] * shade), 0L, 255L));
    }
  } else {
    out.at<unsigned char>(y, x) = static_cast<unsigned char>(std::clamp(std::lround(level * shade * 255.0), 0L, 255L));
  }
}

/// An empty frame of the camera's size in the background level.
cv::Mat blank(const RenderOptions& o) {
  const double b = std::clamp(o.background, 0.0, 1.0) * 255.0;
  return o.colours.empty() ? cv::Mat(o.camera.height, o.camera.width, CV_8UC1, cv::Scalar(b))
                           : cv::Mat(o.camera.height, o.camera.width, CV_8UC3, cv::Scalar::all(b));
}

/// The colour of species sp (white when the list has none for it).
std::array<int, 3> species_colour(const RenderOptions& o, int sp) {
  if (o.colours.empty()) return {0, 0, 0};
  return sp >= 0 && static_cast<std::size_t>(sp) < o.colours.size() ? o.colours[static_cast<std::size_t>(sp)]
                                                                    : std::array<int, 3>{255, 255, 255};
}

/// Where a sphere centre lies for a section: (h, v) in the image plane and its signed distance d
/// from the plane, mm; false when it is behind the θ half-plane's axis (cos(θ − θ0) ≤ 0).
bool in_plane(const RenderOptions& o, double x_mm, double y_mm, double z_mm, double& h, double& v, double& d) {
  v = z_mm;
  switch (o.view) {
    case View::section_x:
      h = y_mm - o.axis_y_mm;
      d = x_mm - o.section_at;
      return true;
    case View::section_y:
      h = x_mm - o.axis_x_mm;
      d = y_mm - o.section_at;
      return true;
    case View::section_theta: {
      const double xr = x_mm - o.axis_x_mm, yr = y_mm - o.axis_y_mm, t0 = o.section_at * std::numbers::pi / 180.0;
      // In the frame turned by θ0: the half-plane is x' > 0, y' = 0.
      const double xp = std::cos(t0) * xr + std::sin(t0) * yr, yp = -std::sin(t0) * xr + std::cos(t0) * yr;
      h = xp;
      d = yp;
      return xp > 0.0;
    }
    case View::top:
      break;
  }
  return false;
}

}  // namespace

cv::Mat render_top_view(const Snapshot& snap, const RenderOptions& o, int n_species) {
  const Camera& cam = o.camera;
  check_camera(cam);
  const bool colour = !o.colours.empty();
  const int w = cam.width, h = cam.height;
  cv::Mat height(h, w, CV_64F, cv::Scalar(-std::numeric_limits<double>::infinity()));
  cv::Mat out = blank(o);
  const int copies = o.sector_deg > 0 ? std::max(1, static_cast<int>(std::lround(360.0 / o.sector_deg))) : 1;
  const double s = cam.px_per_mm;
  for (std::size_t k = 0; k < snap.species.size(); ++k) {
    if (o.hide_prescribed && !snap.motion.empty() && snap.motion[k] >= 0) continue;
    const int sp = snap.species[k];
    const double r_mm = snap.radius[k] * 1e3, r_px = r_mm * s;
    const double z_mm = snap.position[k][2] * 1e3;
    const double x0 = snap.position[k][0] * 1e3 - o.axis_x_mm, y0 = snap.position[k][1] * 1e3 - o.axis_y_mm;
    const double level = species_grey(o, sp, n_species);
    const std::array<int, 3> bgr = species_colour(o, sp);
    for (int c = 0; c < copies; ++c) {
      const double a = c * o.sector_deg * std::numbers::pi / 180.0;
      const double xm = std::cos(a) * x0 - std::sin(a) * y0, ym = std::sin(a) * x0 + std::cos(a) * y0;
      const double px = cam.cx + xm * s, py = cam.cy - ym * s;  // image y points down
      const int xa = std::max(0, static_cast<int>(std::ceil(px - r_px))),
                xb = std::min(w - 1, static_cast<int>(std::floor(px + r_px)));
      const int ya = std::max(0, static_cast<int>(std::ceil(py - r_px))),
                yb = std::min(h - 1, static_cast<int>(std::floor(py + r_px)));
      for (int y = ya; y <= yb; ++y) {
        double* hrow = height.ptr<double>(y);
        for (int x = xa; x <= xb; ++x) {
          const double d2 = ((x - px) * (x - px) + (y - py) * (y - py)) / (r_px * r_px);
          if (d2 > 1.0) continue;
          const double nz = std::sqrt(1.0 - d2);
          const double top = z_mm + r_mm * nz;
          if (top <= hrow[x]) continue;
          hrow[x] = top;
          paint(out, x, y, colour, bgr, level, o.shading ? o.ambient + (1.0 - o.ambient) * nz : 1.0);
        }
      }
    }
  }
  return out;
}

cv::Mat render_section(const Snapshot& snap, const RenderOptions& o, int n_species) {
  if (o.view == View::top) throw std::logic_error("render_section: a top view is render_top_view");
  const Camera& cam = o.camera;
  check_camera(cam);
  if (!(o.thickness_mm >= 0.0)) throw InputError("--thickness must be >= 0 mm");
  const bool colour = !o.colours.empty(), cut = o.thickness_mm == 0.0;
  const int w = cam.width, hgt = cam.height;
  // Per pixel the key of what is drawn there, smallest in front: |d| for a cut (the sphere whose
  // centre is nearest the plane), the depth of the front surface d − R n for a slab.
  cv::Mat front(hgt, w, CV_64F, cv::Scalar(std::numeric_limits<double>::infinity()));
  cv::Mat out = blank(o);
  // A θ section of a periodic sector also meets the copies of the particles in the other sectors.
  const int copies = o.view == View::section_theta && o.sector_deg > 0
                         ? std::max(1, static_cast<int>(std::lround(360.0 / o.sector_deg)))
                         : 1;
  const double s = cam.px_per_mm;
  for (std::size_t k = 0; k < snap.species.size(); ++k) {
    if (o.hide_prescribed && !snap.motion.empty() && snap.motion[k] >= 0) continue;
    const int sp = snap.species[k];
    const double r_mm = snap.radius[k] * 1e3;
    const double level = species_grey(o, sp, n_species);
    const std::array<int, 3> bgr = species_colour(o, sp);
    const double x0 = snap.position[k][0] * 1e3 - o.axis_x_mm, y0 = snap.position[k][1] * 1e3 - o.axis_y_mm;
    for (int c = 0; c < copies; ++c) {
      const double a = c * o.sector_deg * std::numbers::pi / 180.0;
      const double xm = std::cos(a) * x0 - std::sin(a) * y0 + o.axis_x_mm,
                   ym = std::sin(a) * x0 + std::cos(a) * y0 + o.axis_y_mm;
      double hc = 0.0, vc = 0.0, d = 0.0;
      if (!in_plane(o, xm, ym, snap.position[k][2] * 1e3, hc, vc, d)) continue;
      if (cut ? !(std::fabs(d) < r_mm) : !(std::fabs(d) <= 0.5 * o.thickness_mm)) continue;
      const double rr_mm = cut ? std::sqrt(r_mm * r_mm - d * d) : r_mm, rr_px = rr_mm * s;
      const double px = cam.cx + hc * s, py = cam.cy - vc * s;  // image y points down
      const int xa = std::max(0, static_cast<int>(std::ceil(px - rr_px))),
                xb = std::min(w - 1, static_cast<int>(std::floor(px + rr_px)));
      const int ya = std::max(0, static_cast<int>(std::ceil(py - rr_px))),
                yb = std::min(hgt - 1, static_cast<int>(std::floor(py + rr_px)));
      for (int y = ya; y <= yb; ++y) {
        double* frow = front.ptr<double>(y);
        for (int x = xa; x <= xb; ++x) {
          const double q2 = ((x - px) * (x - px) + (y - py) * (y - py)) / (rr_px * rr_px);
          if (q2 > 1.0) continue;
          const double nz = std::sqrt(1.0 - q2);  // toward the viewer (slab)
          const double key = cut ? std::fabs(d) : d - r_mm * nz;
          if (key >= frow[x]) continue;
          frow[x] = key;
          const double shade = !cut && o.shading ? o.ambient + (1.0 - o.ambient) * nz : 1.0;
          paint(out, x, y, colour, bgr, level, shade);
        }
      }
    }
  }
  return out;
}

cv::Mat render_view(const Snapshot& s, const RenderOptions& o, int n_species) {
  return o.view == View::top ? render_top_view(s, o, n_species) : render_section(s, o, n_species);
}

Snapshot snapshot_of(const analysis::Frame& f) {
  Snapshot s;
  s.time = f.time;
  s.species = f.species;
  s.motion = f.motion;
  s.radius = f.radius;
  s.position.resize(f.pos.size());
  for (std::size_t k = 0; k < f.pos.size(); ++k) s.position[k] = {f.pos[k].x, f.pos[k].y, f.pos[k].z};
  return s;
}

namespace {

/// Renders frames 0, every, 2 every, ... of n (frame(i) reads frame i) into out_dir with
/// frames.txt and camera.json: the one output path of our runs and of dumps. n_species: how many
/// species the file names (a frame's larger species index counts too).
int render_sequence(std::size_t n, int n_species, const std::function<Snapshot(std::size_t)>& frame,
                    const fs::path& out_dir, const RenderOptions& o, int every) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir, ec)) throw InputError("cannot create output folder '" + out_dir.string() + "'");
  std::ostringstream list_text;
  list_text.precision(17);
  list_text << "# demix image render: frame time_s\n";
  int written = 0;
  for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(every)) {
    const Snapshot s = frame(i);
    int ns = n_species;
    for (int sp : s.species) ns = std::max(ns, sp + 1);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", written);
    write_image_atomic(out_dir / name, render_view(s, o, ns));
    list_text << name << ' ' << s.time << '\n';
    ++written;
  }
  write_file_atomically(out_dir / "frames.txt", list_text.str());
  save_camera(out_dir / "camera.json", o.camera);
  return written;
}

void check_render_call(const RenderOptions& o, int every) {
  if (every < 1) throw InputError("--every must be >= 1, got " + std::to_string(every));
  check_camera(o.camera);
}

}  // namespace

int render_snapshots(const fs::path& snapshots, const fs::path& out_dir, const RenderOptions& o, int every) {
  check_render_call(o, every);
  const SnapshotFile file(snapshots);
  return render_sequence(
      file.frame_names().size(), static_cast<int>(file.species_names().size()),
      [&file](std::size_t i) { return file.read(i); }, out_dir, o, every);
}

int render_run(const fs::path& run_dir, const fs::path& out_dir, const RenderOptions& o, int every) {
  return render_snapshots(run_dir / "snapshots.h5", out_dir, o, every);
}

int render_dataset(const analysis::Dataset& d, const fs::path& out_dir, const RenderOptions& o, int every) {
  check_render_call(o, every);
  if (d.frames.empty()) throw InputError("'" + d.source + "' holds no frame to render");
  return render_sequence(
      d.frames.size(), static_cast<int>(d.species_names.size()),
      [&d](std::size_t i) { return snapshot_of(d.frames[i]); }, out_dir, o, every);
}

}  // namespace demix::imaging
