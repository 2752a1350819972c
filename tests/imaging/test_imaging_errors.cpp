// Bad input to the imaging library and to `demix image …`: an empty folder, unreadable or
// mixed-size frames, an annulus outside the image, a missing calibration — each an InputError
// naming the file or value and what is allowed, and exit code 2 from the command. Also the
// command's JSON against the known law.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "../support/input_error.hpp"
#include "demix/core/error.hpp"
#include "demix/imaging/analysis.hpp"
#include "demix/imaging/render.hpp"
#include "support.hpp"

using namespace demix::imaging;
using demix::imaging::SyntheticCell;
using demix::imaging::imgtest::TempDir;
namespace fs = std::filesystem;

namespace {

using demix::test_support::input_error_message;

AnalysisOptions calibrated(const SyntheticCell& c) {
  AnalysisOptions o;
  o.r_in_mm = 95;
  o.r_out_mm = 135;
  o.r_outer_mm = c.r_outer_mm;
  o.center_x = c.cx;
  o.center_y = c.cy;
  o.px_per_mm = c.px_per_mm();
  return o;
}

struct CommandRun {
  int code = -1;
  std::string out, err;
};

CommandRun run_demix(const std::string& args, const fs::path& scratch) {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string cmd =
      std::string("'") + DEMIX_BINARY + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CommandRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream o(out), e(err);
  std::stringstream so, se;
  so << o.rdbuf();
  se << e.rdbuf();
  r.out = so.str();
  r.err = se.str();
  return r;
}

void write_png(const fs::path& p, int w, int h) {
  cv::Mat img(h, w, CV_8UC1, cv::Scalar(128));
  ASSERT_TRUE(cv::imwrite(p.string(), img));
}

}  // namespace

TEST(ImagingInput, EmptyFolder) {
  TempDir dir("empty");
  std::ofstream(dir / "notes.txt") << "not a frame\n";
  const std::string m = input_error_message([&] { list_frames(dir.path(), 1.0); });
  EXPECT_NE(m.find(dir.path().string()), std::string::npos) << m;
  EXPECT_NE(m.find(".png, .jpg, .jpeg, .tif, .tiff"), std::string::npos) << m;
  EXPECT_NE(input_error_message([&] { list_frames(dir / "absent", 1.0); }).find("does not exist"), std::string::npos);
  EXPECT_NE(input_error_message([&] { list_frames(dir.path(), 0.0); }).find("--fps"), std::string::npos);
}

TEST(ImagingInput, UnreadableFrame) {
  TempDir dir("corrupt");
  const SyntheticCell c;
  write_sequence(c, dir.path(), 6, 1.0, 1);
  std::ofstream(dir / "frame_003.png", std::ios::trunc) << "\x89PNG truncated";
  const std::string m = input_error_message([&] { analyze_sequence(list_frames(dir.path(), 1.0), calibrated(c)); });
  EXPECT_NE(m.find("frame_003.png"), std::string::npos) << m;
  EXPECT_NE(m.find("PNG, JPEG or TIFF"), std::string::npos) << m;
}

TEST(ImagingInput, MixedSizeFrames) {
  TempDir dir("mixed");
  const SyntheticCell c;
  write_sequence(c, dir.path(), 8, 1.0, 2);
  write_png(dir / "frame_006.png", 320, 400);
  const std::string m = input_error_message([&] { analyze_sequence(list_frames(dir.path(), 1.0), calibrated(c)); });
  EXPECT_NE(m.find("frame_006.png"), std::string::npos) << m;
  EXPECT_NE(m.find("320x400"), std::string::npos) << m;
  EXPECT_NE(m.find("400x400"), std::string::npos) << m;
  EXPECT_NE(m.find("same size"), std::string::npos) << m;
}

TEST(ImagingInput, AnnulusOutsideTheImageOrEmpty) {
  TempDir dir("annulus");
  const SyntheticCell c;
  write_sequence(c, dir.path(), 5, 1.0, 3);
  const auto frames = list_frames(dir.path(), 1.0);
  AnalysisOptions o = calibrated(c);
  o.center_x = 100.0;  // r_out = 135 mm = 168 px reaches x = −68
  std::string m = input_error_message([&] { analyze_sequence(frames, o); });
  EXPECT_NE(m.find("r_out = 135 mm"), std::string::npos) << m;
  EXPECT_NE(m.find("extends beyond the 400x400 px image"), std::string::npos) << m;
  o = calibrated(c);
  o.r_in_mm = 140;
  m = input_error_message([&] { analyze_sequence(frames, o); });
  EXPECT_NE(m.find("--r-in < --r-out"), std::string::npos) << m;
  o = calibrated(c);
  o.r_out_mm = 150;
  EXPECT_NE(input_error_message([&] { analyze_sequence(frames, o); }).find("r_out <= r_outer"), std::string::npos);
}

TEST(ImagingInput, NoRimAndNoCalibration) {
  TempDir dir("norim");
  for (const char* name : {"f0.png", "f1.png", "f2.png", "f3.png", "f4.png"}) write_png(dir / name, 300, 300);
  AnalysisOptions o;
  o.r_in_mm = 95;
  o.r_out_mm = 135;
  o.r_outer_mm = 145;
  const std::string m = input_error_message([&] { analyze_sequence(list_frames(dir.path(), 1.0), o); });
  EXPECT_NE(m.find("--center CX CY and --px-per-mm S"), std::string::npos) << m;
}

TEST(ImagingCommand, BadInputExitsWithCode2) {
  TempDir dir("cli-bad");
  const SyntheticCell c;
  fs::create_directories(dir / "empty");
  write_sequence(c, dir / "corrupt", 5, 1.0, 4);
  std::ofstream(dir / "corrupt" / "frame_002.png", std::ios::trunc) << "garbage";
  write_sequence(c, dir / "mixed", 5, 1.0, 5);
  write_png(dir / "mixed" / "frame_004.png", 400, 300);
  write_sequence(c, dir / "good", 5, 1.0, 6);
  const std::string cal = " --fps 1 --center 203.4 196.7 --px-per-mm " + std::to_string(c.px_per_mm()) +
                          " --r-in 95 --r-out 135 --r-outer 145 --json";
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"image analyze --frames '" + (dir / "empty").string() + "'" + cal, "holds no image"},
      {"image analyze --frames '" + (dir / "corrupt").string() + "'" + cal, "frame_002.png"},
      {"image analyze --frames '" + (dir / "mixed").string() + "'" + cal, "same size"},
      {"image analyze --frames '" + (dir / "good").string() + "' --fps 1 --center 100 196.7 --px-per-mm 1.24 " +
           "--r-in 95 --r-out 135 --r-outer 145",
       "extends beyond"},
      {"image analyze --frames '" + (dir / "good").string() + "' --r-in 95 --r-out 135 --r-outer 145", "--fps"},
      {"image render '" + (dir / "empty").string() + "' --out '" + (dir / "r").string() +
           "' --center 200 200 --px-per-mm 1.3 --size 400 400",
       "snapshots.h5"},
      {"image render '" + (dir / "empty").string() + "' --out '" + (dir / "r").string() + "'", "--camera"},
  };
  for (const Case& k : cases) {
    const CommandRun r = run_demix(k.args, dir.path());
    EXPECT_EQ(r.code, 2) << k.args << "\n" << r.err;
    EXPECT_NE(r.err.find(k.expect), std::string::npos) << k.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(ImagingCommand, AnalyzeJsonRecoversTheLaw) {
  TempDir dir("cli-ok");
  const SyntheticCell c;
  write_sequence(c, dir / "frames", 45, 1.0, 31, {20});
  // Calibration from the rim: no --center / --px-per-mm.
  const CommandRun r =
      run_demix("image analyze --frames '" + (dir / "frames").string() +
                    "' --fps 1 --r-in 95 --r-out 135 --r-outer 145 --json --out '" + (dir / "out").string() + "'",
                dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* k : {"A0", "t0", "td", "A0_err", "t0_err", "td_err", "frames_used", "band_center_mm"}) {
    ASSERT_TRUE(j.contains(k)) << k;
  }
  std::cout << j.dump(2) << '\n';
  EXPECT_TRUE(j.value("converged", false));
  EXPECT_EQ(j.value("reason", std::string("(no reason key)")), "");
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_EQ(j["frames_used"].get<int>(), 44);
  EXPECT_LT(std::abs(j["A0"].get<double>() - c.A0), 3 * j["A0_err"].get<double>());
  EXPECT_LT(std::abs(j["t0"].get<double>() - c.t0), 3 * j["t0_err"].get<double>());
  EXPECT_LT(std::abs(j["td"].get<double>() - c.td), 3 * j["td_err"].get<double>());
  EXPECT_NEAR(j["band_center_mm"].get<double>(), c.band_center_mm, 0.3);
  EXPECT_NEAR(j["calibration"]["px_per_mm"].get<double>(), c.px_per_mm(), 0.01);
  EXPECT_TRUE(fs::exists(dir / "out" / "widths.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "spacetime.png"));
  const Camera cam = load_camera(dir / "out" / "camera.json");
  EXPECT_NEAR(cam.cx, c.cx, 1.0);
  EXPECT_EQ(cam.width, 400);
}

// A record without purging: the zone is there from the first frame at a constant width (t_d long
// before the record, t_0 short; only the frame-to-frame wobble). Rendered frames once
// gave A0 = 129240, t0 = 1.6e7 s, td = -1.22 s with null errors and no flag. Now: exit code 0,
// "converged": false with a reason, null A0, t0, td and errors, the raw optimum under "raw", nan
// in the fitted column of widths.csv, and a warning on stderr.
TEST(ImagingCommand, AnalyzeWithoutPurgingIsNotAResult) {
  TempDir dir("cli-flat");
  SyntheticCell c;
  c.td = -100.0;
  c.t0 = 1.0;
  write_sequence(c, dir / "frames", 30, 1.0, 8);
  const std::string cal = " --center 203.4 196.7 --px-per-mm " + std::to_string(c.px_per_mm());
  const CommandRun r =
      run_demix("image analyze --frames '" + (dir / "frames").string() + "' --fps 1" + cal +
                    " --r-in 95 --r-out 135 --r-outer 145 --json --out '" + (dir / "out").string() + "'",
                dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::cout << "no purging: converged " << j.value("converged", nlohmann::json()).dump() << ", reason "
            << j.value("reason", nlohmann::json()).dump() << ", A0 " << j["A0"].dump() << ", raw "
            << j.value("raw", nlohmann::json()).dump() << '\n';
  EXPECT_FALSE(j.value("converged", true));
  EXPECT_FALSE(j.value("reason", std::string()).empty());
  for (const char* k : {"A0", "t0", "td", "A0_err", "t0_err", "td_err"}) EXPECT_TRUE(j[k].is_null()) << k;
  EXPECT_TRUE(j.contains("raw") && j["raw"]["A0"].is_number());
  EXPECT_NE(r.err.find("demix: warning: image analyze: the purging fit: not a result"), std::string::npos) << r.err;
  std::ifstream widths(dir / "out" / "widths.csv");
  std::string line;
  std::getline(widths, line);
  int rows = 0;
  while (std::getline(widths, line)) {
    ++rows;
    EXPECT_EQ(line.substr(line.rfind(',') + 1), "nan") << line;
  }
  EXPECT_EQ(rows, 30);
}
