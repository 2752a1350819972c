// `demix image render` (top views and vertical sections of a run), `image field` (maps of an
// analyze --grid table), `image flow` (the free surface's angular velocity from photographs) and
// `image overlay` (the [2.2] band over excavation photographs): options and output; the work is
// in demix_imaging (docs/imaging.md).
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "analyze_input.hpp"
#include "commands.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/enum_names.hpp"
#include "demix/core/error.hpp"
#include "demix/imaging/band_overlay.hpp"
#include "demix/imaging/field_map.hpp"
#include "demix/imaging/frames.hpp"
#include "demix/imaging/render.hpp"
#include "demix/imaging/surface_flow.hpp"

namespace demix::app {

namespace {

namespace fs = std::filesystem;
using namespace demix::imaging;

/// The input as `demix analyze` reads it (a run directory, a snapshots.h5, a LAMMPS/LIGGGHTS
/// dump with --format, --species, --fixed-types, --dt) and the view.
struct RenderCmdOptions {
  std::string input, out_dir, camera_file, format, type_names, fixed_types;
  double dt = 0.0;
  std::vector<double> center, grey, axis;
  std::vector<int> size;
  std::vector<std::string> colours;
  double px_per_mm = 0.0, background = 0.0, ambient = 0.35, sector = 0.0;
  bool shading = false, hide_prescribed = false, json = false, quiet = false;
  int every = 1;
  std::string view = "top";
  double at = 0.0, thickness = 0.0;
};

std::array<int, 3> parse_colour(const std::string& s) {
  const std::string hex = !s.empty() && s[0] == '#' ? s.substr(1) : s;
  if (hex.size() != 6 || hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
    throw InputError("--colours entry '" + s + "' is not a colour; allowed: RRGGBB hex, e.g. ff8000");
  }
  const int v = std::stoi(hex, nullptr, 16);
  return {v & 0xff, (v >> 8) & 0xff, (v >> 16) & 0xff};  // BGR
}

/// Renders our snapshots frame by frame (SnapshotFile), a dump through the analysis reader.
int render_input(const RenderCmdOptions& o, const RenderOptions& ro) {
  AnalysisInput in;
  in.input = o.input;
  in.format = o.format;
  in.type_names = o.type_names;
  in.fixed_types = o.fixed_types;
  in.dt = o.dt;
  in.type_names_option = "--species";
  in.require_velocity = false;
  if (resolve_input_format(in) == "ours") return render_snapshots(in.input, o.out_dir, ro, o.every);
  if (o.every < 1) throw InputError("--every must be >= 1, got " + std::to_string(o.every));
  return render_dataset(load_analysis_input(in), o.out_dir, ro, o.every);
}

int run_render(const RenderCmdOptions& o) {
  RenderOptions ro;
  if (!o.camera_file.empty()) {
    ro.camera = load_camera(o.camera_file);
  } else {
    if (o.center.empty() || o.size.empty() || !(o.px_per_mm > 0)) {
      throw InputError(
          "give the camera: --camera FILE (e.g. camera.json written by `image analyze --out`), or "
          "--center CX CY --px-per-mm S --size W H");
    }
    ro.camera = Camera{o.center[0], o.center[1], o.px_per_mm, o.size[0], o.size[1]};
  }
  check_camera(ro.camera);
  for (double g : o.grey) {
    if (!(g >= 0 && g <= 1)) throw InputError("--grey levels must lie in [0, 1], got " + std::to_string(g));
  }
  ro.grey = o.grey;
  for (const std::string& c : o.colours) ro.colours.push_back(parse_colour(c));
  ro.shading = o.shading;
  if (!(o.ambient >= 0 && o.ambient <= 1)) throw InputError("--ambient must lie in [0, 1]");
  ro.ambient = o.ambient;
  if (!(o.background >= 0 && o.background <= 1)) throw InputError("--background must lie in [0, 1]");
  ro.background = o.background;
  if (!o.axis.empty()) {
    ro.axis_x_mm = o.axis[0];
    ro.axis_y_mm = o.axis[1];
  }
  if (o.sector < 0 || o.sector > 360) throw InputError("--sector must lie in (0, 360] degrees");
  ro.sector_deg = o.sector;
  ro.hide_prescribed = o.hide_prescribed;
  ro.view = parse_name(kViewNames, "--view", o.view);
  if ((o.at != 0.0 || o.thickness != 0.0) && ro.view == View::top)
    throw InputError("--at and --thickness are for the sections (--view x, y or theta)");
  if (!(o.thickness >= 0.0)) throw InputError("--thickness must be >= 0 mm (0: a cut through the plane)");
  ro.section_at = o.at;
  ro.thickness_mm = o.thickness;
  const int n = render_input(o, ro);
  if (o.json) {
    std::cout << nlohmann::json{{"frames_written", n},
                                {"out", o.out_dir},
                                {"list", (fs::path(o.out_dir) / "frames.txt").string()}}
                     .dump(2)
              << '\n';
  } else if (!o.quiet) {
    std::cout << "wrote " << n << " frames to " << o.out_dir << " (times in "
              << (fs::path(o.out_dir) / "frames.txt").string() << ")\n";
  }
  return 0;
}

struct FieldCmdOptions {
  std::string csv, out;
  FieldMapOptions map;
  std::vector<double> range;
  bool json = false;
};

int run_field(const FieldCmdOptions& o) {
  if (o.out.empty()) throw InputError("--out FILE.png is required");
  FieldMapOptions mo = o.map;
  if (!o.range.empty()) {
    if (o.range.size() != 2 || !(o.range[1] > o.range[0])) throw InputError("--range LO HI: needs LO < HI");
    mo.value_lo = o.range[0];
    mo.value_hi = o.range[1];
  }
  const FieldMap m = draw_field_map(o.csv, mo);
  write_image_atomic(o.out, m.image);
  const nlohmann::json j{{"out", o.out},
                         {"cells", {m.nx, m.ny}},
                         {"value", mo.value},
                         {"black", m.value_lo},
                         {"white", m.value_hi},
                         {"arrow_px_per_unit", m.arrow_px_per_unit},
                         {"largest_vector", m.largest_vector}};
  if (o.json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << "wrote " << o.out << ": " << m.nx << " x " << m.ny << " cells, " << mo.value << " from " << m.value_lo
              << " (black) to " << m.value_hi << " (white)";
    if (m.arrow_px_per_unit > 0) std::cout << ", arrows " << m.arrow_px_per_unit << " px per unit";
    std::cout << '\n';
  }
  return 0;
}

struct FlowCmdOptions {
  std::string frames_dir, list_file, camera_file, out_dir;
  double fps = 0.0;
  std::vector<double> center;
  SurfaceFlowOptions flow;
  bool json = false;
};

int run_flow(const FlowCmdOptions& o) {
  SurfaceFlowOptions so = o.flow;
  if (!o.camera_file.empty()) {
    const Camera c = load_camera(o.camera_file);
    so.cx = c.cx;
    so.cy = c.cy;
    so.px_per_mm = c.px_per_mm;
  } else {
    if (o.center.size() != 2 || !(so.px_per_mm > 0))
      throw InputError(
          "give the calibration: --camera FILE (camera.json of image analyze), or --center CX CY --px-per-mm S");
    so.cx = o.center[0];
    so.cy = o.center[1];
  }
  std::vector<FrameRef> refs;
  if (!o.list_file.empty()) {
    refs = read_frame_list(o.list_file);
  } else {
    if (o.frames_dir.empty()) throw InputError("give the frames: --frames DIR --fps F, or --list FILE");
    refs = list_frames(o.frames_dir, o.fps);
  }
  std::vector<cv::Mat> frames;
  std::vector<double> times;
  for (const FrameRef& r : refs) {
    frames.push_back(read_grey(r.path));
    times.push_back(r.time);
  }
  const SurfaceFlow s = measure_surface_flow(frames, times, so);
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const nlohmann::json j{
      {"pairs", s.pairs},          {"omega", num(so.omega)},
      {"R_c_mm", num(s.Rc_mm)},    {"R_c_err_mm", num(s.Rc_err_mm)},
      {"W_mm", num(s.W_mm)},       {"W_err_mm", num(s.W_err_mm)},
      {"converged", s.converged},  {"reason", s.reason},
      {"window_px", so.window_px}, {"calibration", {{"center", {so.cx, so.cy}}, {"px_per_mm", so.px_per_mm}}}};
  if (!o.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(o.out_dir, ec);
    if (!fs::is_directory(o.out_dir, ec)) throw InputError("cannot create output folder '" + o.out_dir + "'");
    demix::NumericTable t;
    t.head = {"r_mm", "omega", "omega_err", "omega_over_Omega", "u_theta_mm_s"};
    for (std::size_t b = 0; b < s.r_mm.size(); ++b) {
      t.rows.push_back({s.r_mm[b], s.omega[b], s.omega_err[b],
                        std::isfinite(so.omega) ? s.omega[b] / so.omega : std::nan(""), s.u_theta[b]});
    }
    write_file_atomically((fs::path(o.out_dir) / "surface_flow.csv").string(), demix::table_csv_text(t));
    write_file_atomically((fs::path(o.out_dir) / "surface_flow.json").string(), j.dump(2) + "\n");
  }
  if (o.json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << "surface flow over " << s.pairs << " frame pairs";
    if (s.converged) {
      std::cout << ": R_c = " << s.Rc_mm << " ± " << s.Rc_err_mm << " mm, W = " << s.W_mm << " ± " << s.W_err_mm
                << " mm";
    } else {
      std::cout << " (erf fit: not a result: " << s.reason << ")";
    }
    std::cout << '\n';
  }
  return 0;
}

struct OverlayCmdOptions {
  std::string photo, camera_file, out, colour = "ff0000";
  std::vector<double> center;
  double px_per_mm = 0.0, fill_height = 0.0, split = 0.0, height = 0.0;
  int thickness = 2;
  bool json = false;
};

int run_overlay(const OverlayCmdOptions& o) {
  Camera cam;
  if (!o.camera_file.empty()) {
    cam = load_camera(o.camera_file);
  } else {
    if (o.center.size() != 2 || !(o.px_per_mm > 0))
      throw InputError(
          "give the calibration: --camera FILE (camera.json of image analyze), or --center CX CY --px-per-mm S");
    cam.cx = o.center[0];
    cam.cy = o.center[1];
    cam.px_per_mm = o.px_per_mm;
  }
  const cv::Mat photo = read_grey(o.photo);
  cam.width = photo.cols;
  cam.height = photo.rows;
  const double rc = predicted_band_radius_mm(o.height, o.fill_height, o.split);
  const std::array<int, 3> bgr = parse_colour(o.colour);
  write_image_atomic(o.out, overlay_circle(photo, cam, rc, cv::Scalar(bgr[0], bgr[1], bgr[2]), o.thickness));
  if (o.json) {
    std::cout << nlohmann::json{{"R_c_mm", rc},
                                {"height_mm", o.height},
                                {"fill_height_mm", o.fill_height},
                                {"split_mm", o.split},
                                {"out", o.out}}
                     .dump(2)
              << '\n';
  } else {
    std::cout << "[2.2] at " << o.height << " mm above the base: R_c = " << rc << " mm, drawn on " << o.out << '\n';
  }
  return 0;
}

}  // namespace

void add_image_view_commands(CLI::App* img, Action& action) {
  auto r = std::make_shared<RenderCmdOptions>();
  CLI::App* re = img->add_subcommand(
      "render", "Top views or vertical sections of a run (snapshots.h5) or a LAMMPS/LIGGGHTS dump as PNG frames");
  re->add_option("input", r->input,
                 "a run directory or its snapshots.h5, or a LAMMPS/LIGGGHTS 'dump custom' text file "
                 "(columns id type x y z radius)")
      ->required();
  // Checked with the input (resolve_input_format), so that the message names the file.
  re->add_option("--format", r->format, "ours | lammps | liggghts (default: ours for .h5, else lammps)");
  re->add_option("--species", r->type_names, "LAMMPS: names of atom types, e.g. 1=small,2=large");
  re->add_option("--fixed-types", r->fixed_types,
                 "LAMMPS: atom types that are prescribed (frozen), e.g. 3; --hide-prescribed leaves them out");
  re->add_option("--dt", r->dt, "LAMMPS: seconds per timestep, so that frames.txt holds times in s");
  re->add_option("--out", r->out_dir, "Output folder for frame_NNNNNN.png, frames.txt, camera.json")->required();
  re->add_option("--camera", r->camera_file, "Camera JSON (as written by `image analyze --out`)");
  re->add_option("--center", r->center, "Pixel of the cell axis")->expected(2);
  re->add_option("--px-per-mm", r->px_per_mm, "Scale, px/mm");
  re->add_option("--size", r->size, "Image width and height, px")->expected(2);
  re->add_option("--grey", r->grey, "Grey level 0–1 per species index (default 0.25 ... 0.85)")->delimiter(',');
  re->add_option("--colours", r->colours, "RRGGBB colour per species index: a colour image")->delimiter(',');
  re->add_flag("--shading", r->shading, "Lambert shading with light from +z");
  re->add_option("--ambient", r->ambient, "Ambient fraction of the shading, 0–1 (default 0.35)");
  re->add_option("--background", r->background, "Grey level where no particle is seen (default 0)");
  re->add_option("--axis", r->axis, "Cell axis in simulation coordinates, mm (default 0 0)")->expected(2);
  re->add_option("--sector", r->sector, "The run is a periodic sector of this angle, degrees: fill the circle");
  re->add_flag("--hide-prescribed", r->hide_prescribed, "Leave out glued and wall particles");
  re->add_option("--every", r->every, "Render every N-th snapshot (default 1)");
  re->add_option("--view", r->view,
                 "top (default) | x: the plane x = AT (y right, z up) | y: the plane y = AT (x right, z up) | "
                 "theta: the half-plane at AT degrees about the axis (r right, z up)");
  re->add_option("--at", r->at, "Sections: X0 or Y0 in mm, or theta0 in degrees (default 0)");
  re->add_option("--thickness", r->thickness,
                 "Sections: 0 (default) cuts the plane; > 0 draws whole the spheres within half of it, mm");
  re->add_flag("--json", r->json, "Print JSON");
  re->add_flag("--quiet", r->quiet, "No summary line");
  re->callback([r, &action] { action = [r] { return run_render(*r); }; });

  auto fl = std::make_shared<FlowCmdOptions>();
  CLI::App* fw = img->add_subcommand(
      "flow", "Free-surface angular velocity from consecutive photographs (optical flow) and its erf fit [2.1]");
  fw->add_option("--frames", fl->frames_dir, "Folder of frames, time order = sorted names");
  fw->add_option("--fps", fl->fps, "Frame rate, frames per second");
  fw->add_option("--list", fl->list_file, "List file of 'PATH TIME' lines instead of --frames/--fps");
  fw->add_option("--camera", fl->camera_file, "Calibration JSON (camera.json of image analyze --out)");
  fw->add_option("--center", fl->center, "Cell axis in the image, px")->expected(2);
  fw->add_option("--px-per-mm", fl->flow.px_per_mm, "Scale, px/mm");
  fw->add_option("--r-in", fl->flow.r_in_mm, "Inner radius of the analysed annulus, mm")->required();
  fw->add_option("--r-out", fl->flow.r_out_mm, "Outer radius of the analysed annulus, mm")->required();
  fw->add_option("--bins", fl->flow.bins, "Annuli (default 20)");
  fw->add_option("--omega", fl->flow.omega, "Omega of the rotating disk, rad/s: omega/Omega and the erf fit");
  fw->add_option("--window-px", fl->flow.window_px, "Optical-flow averaging window, px (odd, default 11)");
  fw->add_option("--out", fl->out_dir, "Write surface_flow.csv and surface_flow.json here");
  fw->add_flag("--json", fl->json, "Print JSON");
  fw->callback([fl, &action] { action = [fl] { return run_flow(*fl); }; });

  auto ov = std::make_shared<OverlayCmdOptions>();
  CLI::App* ol = img->add_subcommand(
      "overlay", "The band centre R_c(z) of [2.2] drawn over a photograph of a surface excavated to height z");
  ol->add_option("photo", ov->photo, "the photograph (top view)")->required();
  ol->add_option("--out", ov->out, "PNG to write")->required();
  ol->add_option("--camera", ov->camera_file, "Calibration JSON (camera.json of image analyze --out)");
  ol->add_option("--center", ov->center, "Cell axis in the image, px")->expected(2);
  ol->add_option("--px-per-mm", ov->px_per_mm, "Scale, px/mm");
  ol->add_option("--fill-height", ov->fill_height, "Fill height H, mm")->required();
  ol->add_option("--split", ov->split, "Split radius R_s, mm")->required();
  ol->add_option("--height", ov->height, "Height of the excavated surface above the base, mm")->required();
  ol->add_option("--colour", ov->colour, "RRGGBB of the circle (default ff0000)");
  ol->add_option("--thickness", ov->thickness, "Line width, px (default 2)");
  ol->add_flag("--json", ov->json, "Print JSON");
  ol->callback([ov, &action] { action = [ov] { return run_overlay(*ov); }; });

  auto fm = std::make_shared<FieldCmdOptions>();
  CLI::App* fi = img->add_subcommand(
      "field", "Map of an analyze --grid table: a scalar as grey cells, a vector as arrows (e.g. the r-z roll)");
  fi->add_option("csv", fm->csv, "a table written by demix analyze --grid")->required();
  fi->add_option("--out", fm->out, "PNG to write")->required();
  fi->add_option("--x", fm->map.x, "column of the cell centres to the right (default r_center)");
  fi->add_option("--y", fm->map.y, "column of the cell centres upward (default z_center)");
  fi->add_option("--value", fm->map.value, "scalar column shown as grey, e.g. phi_3mm");
  fi->add_option("--u", fm->map.u, "vector component along x, e.g. v_mix (u_r)");
  fi->add_option("--v", fm->map.v, "vector component along y, e.g. w_mix (u_z)");
  fi->add_option("--range", fm->range, "values shown black and white (default: the column's range)")->expected(2);
  fi->add_option("--cell-px", fm->map.cell_px, "pixels per cell (default 24)");
  fi->add_option("--arrow-scale", fm->map.arrow_px_per_unit, "arrow px per unit of the vector (default: automatic)");
  fi->add_flag("--json", fm->json, "Print JSON");
  fi->callback([fm, &action] { action = [fm] { return run_field(*fm); }; });
}

}  // namespace demix::app
