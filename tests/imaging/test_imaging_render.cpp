// Top views of simulation snapshots: grey-level statistics against the projected areas computed
// analytically, occlusion, orientation, sector copies, shading, and the whole chain
// snapshots.h5 → render → the same analysis as for photographs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "demix/core/error.hpp"
#include "demix/imaging/analysis.hpp"
#include "demix/imaging/render.hpp"
#include "support.hpp"

using namespace demix::imaging;
using demix::imaging::imgtest::SnapFrame;
using demix::imaging::imgtest::TempDir;

namespace {

constexpr double kPi = std::numbers::pi;

Snapshot to_snapshot(const SnapFrame& f) {
  Snapshot s;
  s.time = f.time;
  s.species = f.species;
  s.radius = f.radius;
  s.position = f.position;
  return s;
}

int count_level(const cv::Mat& img, int level) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) n += img.at<unsigned char>(y, x) == level ? 1 : 0;
  }
  return n;
}

// Random sequential placement of discs that do not overlap in projection (z random).
SnapFrame random_layer(int n_small, int n_large, double half_mm, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half_mm, half_mm), uz(0.0, 1.0);
  SnapFrame f;
  auto place = [&](int n, int sp, double r_mm) {
    for (int k = 0; k < n;) {
      const double x = u(rng), y = u(rng);
      if (std::abs(x) > half_mm - r_mm || std::abs(y) > half_mm - r_mm) continue;
      bool free = true;
      for (std::size_t j = 0; j < f.species.size() && free; ++j) {
        const double dx = x - f.position[j][0] * 1e3, dy = y - f.position[j][1] * 1e3;
        free = std::hypot(dx, dy) > r_mm + f.radius[j] * 1e3 + 0.05;
      }
      if (!free) continue;
      f.species.push_back(sp);
      f.radius.push_back(r_mm * 1e-3);
      f.position.push_back({x * 1e-3, y * 1e-3, uz(rng) * 1e-3});
      ++k;
    }
  };
  place(500, 1, 1.5);  // large first, then small in the gaps
  place(n_large - 500, 1, 1.5);
  place(n_small, 0, 1.0);
  return f;
}

}  // namespace

TEST(Render, AreaFractionPerGreyLevelMatchesProjectedArea) {
  const int n_small = 1200, n_large = 600;
  const SnapFrame f = random_layer(n_small, n_large, 75.0, 5);
  RenderOptions o;
  o.camera = Camera{200.0, 200.0, 2.5, 400, 400};
  o.grey = {0.3, 0.8};
  const cv::Mat img = render_top_view(to_snapshot(f), o, 2);
  ASSERT_EQ(img.type(), CV_8UC1);
  const double pixels = 400.0 * 400.0;
  const double small_px = n_small * kPi * std::pow(1.0 * 2.5, 2) / pixels;
  const double large_px = n_large * kPi * std::pow(1.5 * 2.5, 2) / pixels;
  const double got_small = count_level(img, 77) / pixels, got_large = count_level(img, 204) / pixels;
  const double got_bg = count_level(img, 0) / pixels;
  std::cout << "area fractions: small " << got_small << " (analytic " << small_px << "), large " << got_large
            << " (analytic " << large_px << "), background " << got_bg << " (analytic " << 1 - small_px - large_px
            << ")\n";
  EXPECT_NEAR(got_small / small_px, 1.0, 0.01);
  EXPECT_NEAR(got_large / large_px, 1.0, 0.01);
  EXPECT_NEAR(got_bg / (1 - small_px - large_px), 1.0, 0.01);
  // Only the three levels occur (no antialiasing, no shading).
  EXPECT_EQ(count_level(img, 77) + count_level(img, 204) + count_level(img, 0), 400 * 400);
}

TEST(Render, HighestSurfaceIsSeenAndAxesAreOriented) {
  SnapFrame f;
  f.species = {0, 1, 1};
  f.radius = {2e-3, 1e-3, 1e-3};
  // A (big, dark) at the origin; B (small, bright) overlapping it and higher; C below A.
  f.position = {{0, 0, 0}, {1.5e-3, 0, 1.5e-3}, {-1.0e-3, 0, -2.0e-3}};
  RenderOptions o;
  o.camera = Camera{50.0, 50.0, 10.0, 101, 101};
  o.grey = {0.2, 0.9};
  const cv::Mat img = render_top_view(to_snapshot(f), o, 2);
  const int dark = 51, bright = 230;
  EXPECT_EQ(img.at<unsigned char>(50, 50), dark);    // A's centre
  EXPECT_EQ(img.at<unsigned char>(50, 65), bright);  // B's centre, 1.5 mm to the right, on top
  EXPECT_EQ(img.at<unsigned char>(50, 40), dark);    // C's centre is hidden under A
  EXPECT_EQ(img.at<unsigned char>(50, 74), bright);  // B beyond A's rim
  EXPECT_EQ(img.at<unsigned char>(50, 80), 0);       // nothing
  // +y is up in the image: a particle at (10, 20) mm lands at (cx + 10 s, cy − 20 s).
  SnapFrame g;
  g.species = {1};
  g.radius = {0.5e-3};
  g.position = {{1e-3, 2e-3, 0}};
  const cv::Mat img2 = render_top_view(to_snapshot(g), o, 2);
  EXPECT_EQ(img2.at<unsigned char>(30, 60), bright);
  EXPECT_EQ(img2.at<unsigned char>(70, 60), 0);
}

TEST(Render, SectorCopiesFillTheCircleAndShadingFollowsLambert) {
  // One particle in a 90° sector → four copies, rotated by 90° about the axis.
  SnapFrame f;
  f.species = {0};
  f.radius = {2e-3};
  f.position = {{10e-3, 4e-3, 0}};
  RenderOptions o;
  o.camera = Camera{100.0, 100.0, 4.0, 201, 201};
  o.grey = {1.0};
  o.background = 0.0;
  const cv::Mat one = render_top_view(to_snapshot(f), o, 1);
  o.sector_deg = 90.0;
  const cv::Mat four = render_top_view(to_snapshot(f), o, 1);
  EXPECT_EQ(count_level(four, 255), 4 * count_level(one, 255));
  EXPECT_EQ(four.at<unsigned char>(100 - 40, 100 - 16), 255);  // rotated to (−4, 10) mm
  EXPECT_EQ(four.at<unsigned char>(100 + 40, 100 + 16), 255);  // rotated by 270° to (4, −10) mm
  // Shading: at the centre n_z = 1; at 0.8 r, n_z = 0.6 → level (a + (1 − a) 0.6).
  o.sector_deg = 0.0;
  o.shading = true;
  o.ambient = 0.35;
  const cv::Mat sh = render_top_view(to_snapshot(f), o, 1);
  EXPECT_EQ(sh.at<unsigned char>(100 - 16, 140), 255);
  EXPECT_NEAR(sh.at<unsigned char>(100 - 16, 140 + 6) / 255.0, (0.35 + 0.65 * std::sqrt(1 - 0.75 * 0.75)), 0.01);
}

TEST(Render, SnapshotFileRoundTripAndBadFiles) {
  TempDir dir("snapio");
  const SnapFrame f = random_layer(50, 500, 60.0, 9);
  imgtest::write_snapshots(dir / "snapshots.h5", {"small", "large"}, {f, f});
  const SnapshotFile file(dir / "snapshots.h5");
  ASSERT_EQ(file.frame_names().size(), 2u);
  EXPECT_EQ(file.species_names(), (std::vector<std::string>{"small", "large"}));
  const Snapshot s = file.read(1);
  ASSERT_EQ(s.species.size(), f.species.size());
  EXPECT_EQ(s.species, f.species);
  EXPECT_EQ(s.radius, f.radius);
  EXPECT_EQ(s.position[17], f.position[17]);
  EXPECT_THROW(SnapshotFile(dir / "missing.h5"), demix::InputError);
  {
    std::ofstream junk(dir / "junk.h5");
    junk << "not hdf5";
  }
  EXPECT_THROW(SnapshotFile(dir / "junk.h5"), demix::InputError);
}

TEST(Render, RenderedRunGivesTheSameAnalysisAsPhotographs) {
  // A surface layer on a triangular lattice (3 mm spacing) over 60–145 mm; inside the band
  // |r − R_c| < Δr(t)/2 all particles are large (bright), elsewhere a 50/50 mixture.
  const double A0 = 0.1, t0 = 8.0, td = 5.0, rc = 115.6, ro = 145.0;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<SnapFrame> frames;
  for (int i = 0; i < 30; ++i) {
    SnapFrame f;
    f.time = 100.0 + 1.0 * i;  // simulated time: the law starts at 100 + td
    const double dr = purging_law(f.time - 100.0, A0, t0, td) * ro;
    for (int a = -50; a <= 50; ++a) {
      for (int b = -60; b <= 60; ++b) {
        const double x = 3.0 * (a + 0.5 * b), y = 3.0 * std::sqrt(3.0) / 2.0 * b, r = std::hypot(x, y);
        if (r < 60.0 || r > 143.0) continue;
        const bool large = std::abs(r - rc) < 0.5 * dr || u(rng) < 0.5;
        f.species.push_back(large ? 1 : 0);
        f.radius.push_back(large ? 1.45e-3 : 1.0e-3);
        f.position.push_back({x * 1e-3, y * 1e-3, (large ? 0.3 : 0.0) * 1e-3});
      }
    }
    frames.push_back(std::move(f));
  }
  TempDir run("run"), out("render");
  imgtest::write_snapshots(run / "snapshots.h5", {"small", "large"}, frames);
  RenderOptions o;
  o.camera = Camera{200.0, 200.0, 1.3, 400, 400};
  o.grey = {0.3, 0.8};
  o.shading = true;
  ASSERT_EQ(render_run(run.path(), out.path(), o, 1), 30);
  const Camera cam = load_camera(out / "camera.json");
  AnalysisOptions ao;
  ao.r_in_mm = 95;
  ao.r_out_mm = 135;
  ao.r_outer_mm = ro;
  ao.center_x = cam.cx;
  ao.center_y = cam.cy;
  ao.px_per_mm = cam.px_per_mm;
  const AnalysisResult r = analyze_sequence(read_frame_list(out / "frames.txt"), ao);
  const PurgingFit& fit = r.fit;
  std::cout << "rendered run: A0 " << fit.A0 << " ± " << fit.A0_err << " (true " << A0 << "), t0 " << fit.t0 << " ± "
            << fit.t0_err << " (true " << t0 << "), td " << fit.td << " ± " << fit.td_err << " (true " << 100 + td
            << "), band centre " << r.band_center_mm << " (true " << rc << ")\n";
  EXPECT_EQ(r.frames_used(), 30);
  // The grey-level profile is the zone convolved with the particle discs (3 mm across), so the
  // zone is resolved to about a particle radius: the plateau width A0 R_o to 1 mm; a young zone
  // narrower than a particle reads late, which lengthens t0 (by 13 % here) and delays td.
  EXPECT_NEAR(fit.A0 * ro, A0 * ro, 1.0);
  EXPECT_NEAR(fit.t0 / t0, 1.0, 0.15);
  EXPECT_NEAR(fit.td, 100.0 + td, 1.0);
  EXPECT_NEAR(r.band_center_mm, rc, 0.5);
}
