// `demix image analyze`: shear-band purging from a top-view image sequence [SPEC §5], and
// `demix image synth`; the subcommands on views and measured surfaces are in cmd_image_views.cpp.
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "commands.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/enum_names.hpp"
#include "demix/core/error.hpp"
#include "demix/imaging/analysis.hpp"
#include "demix/imaging/frames.hpp"
#include "demix/imaging/render.hpp"
#include "demix/imaging/synthetic.hpp"
#include "fit_report.hpp"

namespace demix::app {

namespace {

namespace fs = std::filesystem;
using namespace demix::imaging;

/// --background: how the lighting is normalised.
constexpr std::array<NamedValue<Background>, 3> kBackgrounds{
    {{"reference", Background::reference}, {"self", Background::self}, {"none", Background::none}}};
/// --purged: the sign of the purged zone's contrast (0: detected from the frames).
constexpr std::array<NamedValue<int>, 3> kPurgedSigns{{{"auto", 0}, {"bright", 1}, {"dark", -1}}};

struct AnalyzeOptions {
  std::string frames_dir, list_file, out_dir, background = "reference", purged = "auto";
  double fps = 0.0;
  std::vector<double> center;
  double px_per_mm = 0.0, r_in = 0.0, r_out = 0.0, r_outer = 0.0, bin = 0.0, background_sigma = 10.0;
  double cutoff = std::nan(""), cutoff_fraction = 0.5;
  bool json = false;
};

// Space–time map, widths and the result, for figures (python/demix_figures/imaging_compare.py).
void write_outputs(const fs::path& dir, const AnalysisResult& r, const AnalysisOptions& ao, const nlohmann::json& out) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) throw InputError("cannot create output folder '" + dir.string() + "'");
  std::ostringstream map;
  map.precision(8);
  map << "time_s";
  for (double rr : r.radius_mm) map << ',' << rr;
  map << '\n';
  std::ostringstream widths;
  widths.precision(10);
  widths << "frame,time_s,used,width_mm,zone_center_mm,fit_width_mm\n";
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    if (r.used[i]) {
      map << r.frames[i].time;
      for (double v : r.profiles[i]) map << ',' << v;
      map << '\n';
    }
    widths << r.frames[i].path.filename().string() << ',' << r.frames[i].time << ',' << (r.used[i] ? 1 : 0) << ','
           << r.width_mm[i] << ',' << r.zone_center_mm[i] << ','
           << (r.fit.converged ? purging_law(r.frames[i].time, r.fit.A0, r.fit.t0, r.fit.td) * ao.r_outer_mm
                               : std::nan(""))
           << '\n';
  }
  write_file_atomically(dir / "spacetime.csv", map.str());
  write_file_atomically(dir / "widths.csv", widths.str());
  write_file_atomically(dir / "result.json", out.dump(2) + "\n");
  // The space–time map as an image: time down, radius to the right, grey stretched over the
  // baseline..purged range.
  cv::Mat img(r.frames_used(), static_cast<int>(r.radius_mm.size()), CV_8UC1);
  int row = 0;
  const double lo = std::min(r.baseline, r.purged_level), hi = std::max(r.baseline, r.purged_level);
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    if (!r.used[i]) continue;
    for (std::size_t b = 0; b < r.radius_mm.size(); ++b) {
      const double v = hi > lo ? (r.profiles[i][b] - lo) / (hi - lo) : 0.5;
      img.at<unsigned char>(row, static_cast<int>(b)) =
          static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
    }
    ++row;
  }
  if (img.rows > 0) {
    cv::Mat big;
    cv::resize(img, big, cv::Size(img.cols * 4, img.rows * 4), 0, 0, cv::INTER_NEAREST);
    write_image_atomic(dir / "spacetime.png", big);
  }
  Camera cam{r.calibration.cx, r.calibration.cy, r.calibration.px_per_mm, r.width_px, r.height_px};
  save_camera(dir / "camera.json", cam);
}

int run_analyze(const AnalyzeOptions& o) {
  std::vector<FrameRef> frames;
  if (!o.list_file.empty()) {
    frames = read_frame_list(o.list_file);
  } else if (!o.frames_dir.empty()) {
    if (!(o.fps > 0))
      throw InputError("--fps F (frames per second, > 0) is required with --frames, unless --list is given");
    frames = list_frames(o.frames_dir, o.fps);
  } else {
    throw InputError("give the frames: --frames DIR with --fps F, or --list FILE");
  }
  AnalysisOptions ao;
  ao.r_in_mm = o.r_in;
  ao.r_out_mm = o.r_out;
  ao.r_outer_mm = o.r_outer;
  if (!o.center.empty()) {
    ao.center_x = o.center[0];
    ao.center_y = o.center[1];
  }
  if (o.px_per_mm != 0.0) ao.px_per_mm = o.px_per_mm;
  ao.bin_mm = o.bin;
  ao.background = parse_name(kBackgrounds, "--background", o.background);
  ao.background_sigma_mm = o.background_sigma;
  if (std::isfinite(o.cutoff)) ao.cutoff_level = o.cutoff;
  ao.cutoff_fraction = o.cutoff_fraction;
  ao.purged_sign = parse_name(kPurgedSigns, "--purged", o.purged);
  const AnalysisResult r = analyze_sequence(frames, ao);
  const PurgingFit& f = r.fit;
  nlohmann::json cal = {{"center_px", {r.calibration.cx, r.calibration.cy}},
                        {"px_per_mm", r.calibration.px_per_mm},
                        {"from_rim", r.calibration.from_rim}};
  if (r.calibration.rim) {
    const RimDetection& d = *r.calibration.rim;
    cal["rim_px"] = {{"cx", d.circle.cx},
                     {"cy", d.circle.cy},
                     {"r", d.circle.r},
                     {"edge_points", d.edge_points},
                     {"rms_px", d.rms_px}};
  }
  nlohmann::json raw = nlohmann::json::object();
  const char* names[3] = {"A0", "t0", "td"};
  for (std::size_t k = 0; k < 3; ++k) {
    raw[names[k]] = number_or_null(f.raw_values[k]);
    raw[std::string(names[k]) + "_err"] = number_or_null(f.raw_errors[k]);
  }
  raw["optimizer_converged"] = f.optimizer_converged;
  raw["optimizer_status"] = f.optimizer_status;
  raw["condition"] = number_or_null(f.condition);
  if (!f.converged) warn_not_a_result("image analyze: the purging fit", f.reason);
  nlohmann::json out = {{"A0", number_or_null(f.A0)},
                        {"t0", number_or_null(f.t0)},
                        {"td", number_or_null(f.td)},
                        {"A0_err", number_or_null(f.A0_err)},
                        {"t0_err", number_or_null(f.t0_err)},
                        {"td_err", number_or_null(f.td_err)},
                        {"converged", f.converged},
                        {"reason", f.reason},
                        {"raw", raw},
                        {"frames_used", r.frames_used()},
                        {"band_center_mm", r.band_center_mm},
                        {"frames_total", static_cast<int>(r.frames.size())},
                        {"frames_skipped", r.skipped},
                        {"fit_rms", f.rms},
                        {"baseline", r.baseline},
                        {"purged_level", r.purged_level},
                        {"cutoff", r.cutoff},
                        {"calibration", cal}};
  if (!o.out_dir.empty()) write_outputs(o.out_dir, r, ao, out);
  if (o.json) {
    std::cout << out.dump(2) << '\n';
  } else {
    std::cout << "calibration: centre (" << r.calibration.cx << ", " << r.calibration.cy << ") px, "
              << r.calibration.px_per_mm << " px/mm" << (r.calibration.from_rim ? " (from the detected rim)" : "")
              << '\n';
    if (r.calibration.rim) {
      std::cout << "rim: radius " << r.calibration.rim->circle.r << " px from " << r.calibration.rim->edge_points
                << " edge points, rms " << r.calibration.rim->rms_px << " px\n";
    }
    std::cout << "frames: " << r.frames_used() << " used of " << r.frames.size() << '\n';
    for (const std::string& s : r.skipped) std::cout << "  skipped " << s << '\n';
    std::cout << "band centre " << r.band_center_mm << " mm; cutoff " << r.cutoff << " (baseline " << r.baseline
              << ", purged " << r.purged_level << ")\n"
              << "A0 = " << f.A0 << " ± " << f.A0_err << ", t0 = " << f.t0 << " ± " << f.t0_err << " s, td = " << f.td
              << " ± " << f.td_err << " s (rms " << f.rms << ")" << (f.converged ? "" : " — not a result: " + f.reason)
              << '\n';
  }
  return 0;
}

struct SynthOptions {
  std::string out_dir;
  SyntheticCell cell;
  int frames = 45;
  double fps = 1.0;
  unsigned seed = 1;
  std::vector<int> overexposed, occluded;
};

int run_synth(const SynthOptions& o) {
  const std::vector<double> w = write_sequence(o.cell, o.out_dir, o.frames, o.fps, o.seed, o.overexposed, o.occluded);
  std::cout << "wrote " << w.size() << " frames to " << o.out_dir << ": rim centre (" << o.cell.cx << ", " << o.cell.cy
            << ") px, radius " << o.cell.rim_px << " px = R_o " << o.cell.r_outer_mm << " mm (" << o.cell.px_per_mm()
            << " px/mm); law A0 " << o.cell.A0 << ", t0 " << o.cell.t0 << " s, td " << o.cell.td << " s; band centre "
            << o.cell.band_center_mm << " mm\n";
  return 0;
}

}  // namespace

void add_image_command(CLI::App& app, Action& action) {
  CLI::App* img = app.add_subcommand("image", "Experiment image analysis and top-view rendering of runs");
  img->require_subcommand(1);

  auto a = std::make_shared<AnalyzeOptions>();
  CLI::App* an = img->add_subcommand("analyze", "Shear-band purging from a top-view image sequence (SPEC §5)");
  an->add_option("--frames", a->frames_dir, "Folder of frames (.png .jpg .jpeg .tif .tiff), time order = sorted names");
  an->add_option("--fps", a->fps, "Frame rate, frames per second (frame i at t = i / fps)");
  an->add_option("--list", a->list_file, "List file of 'PATH TIME' lines instead of --frames/--fps");
  an->add_option("--center", a->center, "Cell axis in the image, px (default: centre of the detected rim)")
      ->expected(2);
  an->add_option("--px-per-mm", a->px_per_mm, "Scale, px/mm (default: rim radius / --r-outer)");
  an->add_option("--r-in", a->r_in, "Inner radius of the analysed annulus, mm")->required();
  an->add_option("--r-out", a->r_out, "Outer radius of the analysed annulus, mm")->required();
  an->add_option("--r-outer", a->r_outer, "Container radius R_o, mm (Δr is fitted as Δr/R_o)")->required();
  an->add_option("--bin", a->bin, "Radial bin width, mm (default: half a pixel)");
  an->add_option("--background", a->background, "Lighting normalisation: reference (default), self, none");
  an->add_option("--background-sigma", a->background_sigma, "Blur of the background estimate, mm (default 10)");
  an->add_option("--cutoff", a->cutoff, "Cutoff as a normalised grey level (default: from --cutoff-fraction)");
  an->add_option("--cutoff-fraction", a->cutoff_fraction,
                 "Cutoff as the fraction of the way from the mixed baseline to the purged level (default 0.5)");
  an->add_option("--purged", a->purged, "Purged zone is bright, dark or auto (default)");
  an->add_option("--out", a->out_dir, "Write spacetime.csv/.png, widths.csv, result.json, camera.json here");
  an->add_flag("--json", a->json, "Print JSON");
  an->callback([a, &action] { action = [a] { return run_analyze(*a); }; });

  auto sy = std::make_shared<SynthOptions>();
  CLI::App* sn = img->add_subcommand("synth", "Write a synthetic top-view sequence with a known purging law");
  sn->add_option("--out", sy->out_dir, "Output folder for frame_NNN.png")->required();
  sn->add_option("--frames", sy->frames, "Number of frames (default 45)");
  sn->add_option("--fps", sy->fps, "Frame rate (default 1)");
  sn->add_option("--seed", sy->seed, "Random seed (default 1)");
  sn->add_option("--A0", sy->cell.A0, "Plateau width over R_o (default 0.12)");
  sn->add_option("--t0", sy->cell.t0, "Growth time, s (default 9)");
  sn->add_option("--td", sy->cell.td, "Delay, s (default 6)");
  sn->add_option("--band-center", sy->cell.band_center_mm, "Band centre, mm (default 115.6)");
  sn->add_option("--noise", sy->cell.noise, "Pixel noise, grey levels (default 0.03)");
  sn->add_option("--wobble", sy->cell.wobble_mm, "Random per-frame change of the width, mm (default 0.3)");
  sn->add_option("--overexposed", sy->overexposed, "Indices of frames to overexpose")->delimiter(',');
  sn->add_option("--occluded", sy->occluded, "Indices of frames with an object over the band")->delimiter(',');
  sn->callback([sy, &action] { action = [sy] { return run_synth(*sy); }; });

  add_image_view_commands(img, action);
}

}  // namespace demix::app
