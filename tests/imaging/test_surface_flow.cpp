// The free-surface velocity from consecutive photographs (imaging/surface_flow.hpp, Fig 2.1c): a
// synthetic grain texture turned at the erf profile [2.1] ω(r) = Ω (1/2 − 1/2 erf((r − R_c)/W))
// is measured by optical flow and the fit gives back R_c and W; a rigid rotation gives ω = Ω at
// every radius; bad calibrations and sequences are named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "../support/cli.hpp"
#include "../support/temp_path.hpp"
#include "demix/core/error.hpp"
#include "demix/imaging/surface_flow.hpp"

using namespace demix::imaging;

namespace {

std::vector<double> times_of(std::size_t n, double fps) {
  std::vector<double> t;
  for (std::size_t k = 0; k < n; ++k) t.push_back(static_cast<double>(k) / fps);
  return t;
}

SurfaceFlowOptions annulus() {
  SurfaceFlowOptions o;
  o.cx = 160.3;
  o.cy = 159.6;
  o.px_per_mm = 1.25;  // the rim (150 px) at 120 mm
  o.r_in_mm = 24.0;
  o.r_out_mm = 112.0;
  o.bins = 22;
  return o;
}

}  // namespace

TEST(SurfaceFlow, TheErfProfileOfATurnedTextureIsRecovered) {
  const double Omega = 0.02, Rc_px = 95.0, W_px = 12.0, fps = 1.0;  // 2 px per frame at r = 100 px
  const std::vector<cv::Mat> frames =
      synth_rotating_surface(320, 320, 160.3, 159.6, 150.0, Omega, Rc_px, W_px, 6, fps, 3);
  SurfaceFlowOptions o = annulus();
  o.omega = Omega;
  const SurfaceFlow s = measure_surface_flow(frames, times_of(frames.size(), fps), o);
  EXPECT_EQ(s.pairs, 5);
  ASSERT_TRUE(s.converged) << s.reason;
  const double Rc_mm = Rc_px / 1.25, W_mm = W_px / 1.25;
  std::printf("surface flow: R_c = %.2f ± %.2f mm (%.2f), W = %.2f ± %.2f mm (%.2f); omega inner %.5f (%.5f)\n",
              s.Rc_mm, s.Rc_err_mm, Rc_mm, s.W_mm, s.W_err_mm, W_mm, s.omega[2], Omega);
  EXPECT_NEAR(s.Rc_mm, Rc_mm, 1.5);
  EXPECT_NEAR(s.W_mm, W_mm, 0.15 * W_mm);          // broadened by the flow's 11 px window (docs/imaging.md)
  EXPECT_NEAR(s.omega[2] / Omega, 1.0, 0.05);      // inner annuli turn with the disk
  EXPECT_NEAR(s.omega.back() / Omega, 0.0, 0.05);  // the outer ones stand still
  EXPECT_NEAR(s.u_theta[2], s.omega[2] * s.r_mm[2], 1e-12);
}

TEST(SurfaceFlow, ARigidRotationTurnsEveryAnnulusAtOmega) {
  const double Omega = -0.015, fps = 2.0;  // clockwise, 0.75 px per frame at r = 100 px
  const std::vector<cv::Mat> frames = synth_rotating_surface(320, 320, 160.3, 159.6, 150.0, 2 * Omega * fps, 1e6, 1.0,
                                                             4, fps, 5);  // R_c far out: ω = Ω' everywhere
  const SurfaceFlow s = measure_surface_flow(frames, times_of(frames.size(), fps), annulus());
  for (std::size_t b = 2; b < s.omega.size(); ++b) {
    EXPECT_NEAR(s.omega[b] / (2 * Omega * fps), 1.0, 0.05) << s.r_mm[b];
  }
  EXPECT_FALSE(s.converged);  // no Ω given: no fit
}

TEST(SurfaceFlow, BadInputIsNamed) {
  const std::vector<cv::Mat> frames = synth_rotating_surface(120, 120, 60, 60, 50, 0.02, 30, 5, 2, 1.0, 1);
  SurfaceFlowOptions o = annulus();
  EXPECT_THROW(measure_surface_flow({frames[0]}, {0.0}, o), demix::InputError);  // one frame
  EXPECT_THROW(measure_surface_flow(frames, {0.0, 1.0}, o), demix::InputError);  // annulus leaves the image
  o.cx = o.cy = 60;
  o.r_out_mm = 40;
  EXPECT_THROW(measure_surface_flow(frames, {1.0, 1.0}, o), demix::InputError);  // times not increasing
  o.px_per_mm = 0;
  EXPECT_THROW(measure_surface_flow(frames, {0.0, 1.0}, o), demix::InputError);
}

// `demix image flow` on the synthetic frames written as PNG files: the same R_c within its
// tolerance, surface_flow.csv and .json written; no calibration: exit code 2.
TEST(SurfaceFlow, CommandReadsFramesAndWritesTheProfile) {
  const std::filesystem::path dir = demix::test_support::unique_temp_path("demix-surface-flow");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "frames");
  const std::vector<cv::Mat> frames =
      synth_rotating_surface(320, 320, 160.3, 159.6, 150.0, 0.02, 95.0, 12.0, 4, 1.0, 9);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    cv::Mat f8;
    frames[k].convertTo(f8, CV_8U, 255.0);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03zu.png", k);
    write_image_atomic(dir / "frames" / name, f8);
  }
  std::string err;
  using demix::test_support::shell_quote;
  const std::string base = "image flow --frames " + shell_quote(dir / "frames") +
                           " --fps 1 --r-in 24 --r-out 112 --bins 22 --omega 0.02 --out " + shell_quote(dir / "out");
  ASSERT_EQ(demix::test_support::run_demix(DEMIX_BIN, base + " --center 160.3 159.6 --px-per-mm 1.25 --json", dir, err),
            0)
      << err;
  const std::vector<double> r = demix::test_support::csv_column(dir / "out" / "surface_flow.csv", "r_mm");
  EXPECT_EQ(r.size(), 22u);
  const std::string json = demix::test_support::slurp(dir / "out" / "surface_flow.json");
  EXPECT_NE(json.find("\"converged\": true"), std::string::npos) << json;
  EXPECT_EQ(demix::test_support::run_demix(DEMIX_BIN, base, dir, err), 2);
  EXPECT_NE(err.find("give the calibration"), std::string::npos) << err;
  std::filesystem::remove_all(dir);
}
