// The [2.2] band centre over an excavation photograph (imaging/band_overlay.hpp, Fig 2.3k–m): R_c
// is R_s at the base and R_s (1 − (H/R_s)^{5/2}) at the free surface, the same in mm as the
// analysis gives in m, and the circle is drawn at that radius about the calibrated axis; heights
// outside the fill are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "../support/cli.hpp"
#include "../support/temp_path.hpp"
#include "demix/analysis/shear_band.hpp"
#include "demix/core/error.hpp"
#include "demix/imaging/band_overlay.hpp"
#include "demix/imaging/frames.hpp"

using namespace demix::imaging;

TEST(BandOverlay, ThePredictedRadiusAndItsCircle) {
  const double H = 35.0, Rs = 121.0;
  EXPECT_NEAR(predicted_band_radius_mm(0.0, H, Rs), Rs, 1e-9);
  EXPECT_NEAR(predicted_band_radius_mm(H, H, Rs), Rs * (1.0 - std::pow(H / Rs, 2.5)), 1e-9);
  const double rc = predicted_band_radius_mm(20.0, H, Rs);
  EXPECT_NEAR(rc, 1e3 * demix::analysis::predicted_band_centre(0.020, 0.035, 0.121), 1e-9);
  EXPECT_THROW(predicted_band_radius_mm(40.0, H, Rs), demix::InputError);
  EXPECT_THROW(predicted_band_radius_mm(10.0, 130.0, Rs), demix::InputError);

  const cv::Mat photo(300, 300, CV_32F, cv::Scalar(0.5));
  const Camera cam{150.0, 150.0, 1.2, 300, 300};
  const cv::Mat out = overlay_circle(photo, cam, 100.0, cv::Scalar(0, 0, 255), 3);
  ASSERT_EQ(out.type(), CV_8UC3);
  const cv::Vec3b on = out.at<cv::Vec3b>(150, 150 + 120), inside = out.at<cv::Vec3b>(150, 150 + 100);
  EXPECT_GT(on[2], 200);  // red on the circle (r = 100 mm = 120 px)
  EXPECT_LT(on[0], 60);
  EXPECT_EQ(inside[2], inside[0]);  // grey inside it
  EXPECT_EQ(out.at<cv::Vec3b>(150 - 120, 150)[2], on[2]);
}

TEST(BandOverlay, CommandDrawsAndRefusesHeightsOutsideTheFill) {
  const std::filesystem::path dir = demix::test_support::unique_temp_path("demix-band-overlay");
  std::filesystem::create_directories(dir);
  write_image_atomic(dir / "photo.png", cv::Mat(200, 200, CV_8U, cv::Scalar(128)));
  std::string err;
  using demix::test_support::shell_quote;
  const std::string base = "image overlay " + shell_quote(dir / "photo.png") + " --out " + shell_quote(dir / "o.png") +
                           " --center 100 100 --px-per-mm 0.6 --fill-height 35 --split 121";
  ASSERT_EQ(demix::test_support::run_demix(DEMIX_BIN, base + " --height 20 --json", dir, err), 0) << err;
  EXPECT_EQ(cv::imread((dir / "o.png").string()).cols, 200);
  EXPECT_EQ(demix::test_support::run_demix(DEMIX_BIN, base + " --height 50", dir, err), 2);
  EXPECT_NE(err.find("--height 50 mm"), std::string::npos) << err;
  std::filesystem::remove_all(dir);
}
