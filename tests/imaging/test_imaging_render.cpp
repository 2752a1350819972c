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
#include "demix/imaging/field_map.hpp"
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

// Sections (Figs 4.5, 4.6, 4.13, 5.1e–h, 6.2a,b): a cut through x = X0 shows each sphere as the disc
// of radius sqrt(R² − d²) at its (y, z), spheres farther than R from the plane not at all; the
// half-plane θ = θ0 puts a sphere at r = |x − axis| to the right; a slab draws the spheres within
// its half-thickness whole, the nearest to the viewer in front; a sector's copies are cut too.
TEST(Render, SectionsCutThePlaneAndPlaceTheSpheresAtTheirInPlaneCoordinates) {
  SnapFrame f;
  f.species = {0, 1, 1};
  f.radius = {2e-3, 1e-3, 1e-3};
  // A: 1.2 mm in front of the plane x = 5 mm (cut disc radius 1.6 mm) at (y, z) = (3, 4) mm;
  // B: on the plane at (y, z) = (−6, 2) mm; C: 1.5 mm behind it (beyond its radius).
  f.position = {{6.2e-3, 3e-3, 4e-3}, {5e-3, -6e-3, 2e-3}, {3.5e-3, 8e-3, 8e-3}};
  RenderOptions o;
  o.view = View::section_x;
  o.section_at = 5.0;
  o.camera = Camera{100.0, 100.0, 10.0, 201, 201};
  o.grey = {0.2, 0.9};
  const cv::Mat cut = render_section(to_snapshot(f), o, 2);
  const int dark = 51, bright = 230;
  const double r_cut_px = std::sqrt(2.0 * 2.0 - 1.2 * 1.2) * 10.0;  // 16 px
  EXPECT_NEAR(count_level(cut, dark), kPi * r_cut_px * r_cut_px, 0.02 * kPi * r_cut_px * r_cut_px);
  EXPECT_NEAR(count_level(cut, bright), kPi * 10.0 * 10.0, 0.03 * kPi * 100.0);  // B only: C is not cut
  EXPECT_EQ(cut.at<unsigned char>(100 - 40, 100 + 30), dark);                    // A at y = 3, z = 4 mm
  EXPECT_EQ(cut.at<unsigned char>(100 - 20, 100 - 60), bright);                  // B at y = −6, z = 2 mm
  EXPECT_EQ(cut.at<unsigned char>(100 - 80, 100 + 80), 0);                       // C's place: nothing
  // A slab of 4 mm about the plane: A and C (|d| ≤ 2 mm) whole, B too.
  o.thickness_mm = 4.0;
  const cv::Mat slab = render_section(to_snapshot(f), o, 2);
  EXPECT_NEAR(count_level(slab, dark), kPi * 20.0 * 20.0, 0.02 * kPi * 400.0);
  EXPECT_EQ(slab.at<unsigned char>(100 - 80, 100 + 80), bright);  // C now
  // The y section: x to the right.
  o.view = View::section_y;
  o.section_at = -6.0;
  o.thickness_mm = 0.0;
  const cv::Mat ycut = render_section(to_snapshot(f), o, 2);
  EXPECT_EQ(ycut.at<unsigned char>(100 - 20, 100 + 50), bright);  // B at x = 5, z = 2 mm
  EXPECT_EQ(count_level(ycut, dark), 0);

  // θ section of a sector run: one sphere at r = 50 mm, θ = 10° in a 90° sector, cut at θ0 = 100°:
  // the copy turned by 90° lies on that half-plane, at r = 50 mm to the right.
  SnapFrame g;
  g.species = {0};
  g.radius = {2e-3};
  g.position = {{50e-3 * std::cos(10 * kPi / 180), 50e-3 * std::sin(10 * kPi / 180), 3e-3}};
  RenderOptions t;
  t.view = View::section_theta;
  t.section_at = 100.0;
  t.camera = Camera{10.0, 60.0, 2.0, 141, 81};
  t.grey = {1.0};
  EXPECT_EQ(count_level(render_section(to_snapshot(g), t, 1), 255), 0);  // no sector: nothing there
  t.sector_deg = 90.0;
  const cv::Mat rz = render_section(to_snapshot(g), t, 1);
  EXPECT_EQ(rz.at<unsigned char>(60 - 6, 10 + 100), 255);   // r = 50 mm, z = 3 mm
  EXPECT_NEAR(count_level(rz, 255), kPi * 4.0 * 4.0, 6.0);  // the whole disc (on the plane), R = 4 px
  EXPECT_THROW(render_section(to_snapshot(g), RenderOptions{}, 1), std::logic_error);
}

// The field map of an r–z grid table (Figs 4.5, 4.13): each cell's grey level is its value on the
// column's range (nan mid-grey), each cell has a red arrow along its (u, v) with the longest 0.9
// cells long, y up; a table that is not a full grid is named.
TEST(FieldMap, CellsShowTheValueAndArrowsTheVector) {
  const TempDir dir("field_map");
  const std::filesystem::path csv = dir.path() / "grid.csv";
  {
    std::ofstream o(csv);
    o << "r_center,z_center,phi_l,v_mix,w_mix\n";
    // 3 radii × 2 heights; phi from 0 to 1; a roll: up at r = 0.11, out at the top, nan at one cell.
    o << "0.11,0.005,0.0,0,1\n0.12,0.005,0.5,1,0\n0.13,0.005,nan,0,-1\n";
    o << "0.11,0.015,0.25,0,0.5\n0.12,0.015,0.75,0,0\n0.13,0.015,1.0,-1,0\n";
  }
  FieldMapOptions fo;
  fo.value = "phi_l";
  fo.u = "v_mix";
  fo.v = "w_mix";
  fo.x = "r_center";
  fo.y = "z_center";
  fo.cell_px = 40;
  const FieldMap m = draw_field_map(csv, fo);
  ASSERT_EQ(m.nx, 3);
  ASSERT_EQ(m.ny, 2);
  EXPECT_EQ(m.image.cols, 120);
  EXPECT_EQ(m.image.rows, 80);
  EXPECT_DOUBLE_EQ(m.value_lo, 0.0);
  EXPECT_DOUBLE_EQ(m.value_hi, 1.0);
  EXPECT_NEAR(m.arrow_px_per_unit, 0.9 * 40 / 1.0, 1e-12);
  auto grey = [&](int i, int j) { return static_cast<int>(m.image.at<cv::Vec3b>(j * 40 + 3, i * 40 + 3)[1]); };
  EXPECT_EQ(grey(0, 1), 0);    // bottom left: phi 0 → black (image rows count down)
  EXPECT_EQ(grey(1, 1), 128);  // 0.5
  EXPECT_EQ(grey(2, 1), 128);  // nan: mid-grey
  EXPECT_EQ(grey(0, 0), 64);   // top left: 0.25
  EXPECT_EQ(grey(2, 0), 255);  // 1
  // The arrow of the bottom-middle cell points to the right: red at its right part, not above.
  const cv::Vec3b right = m.image.at<cv::Vec3b>(60, 60 + 12), above = m.image.at<cv::Vec3b>(60 - 12, 60);
  EXPECT_GT(right[2], 200);
  EXPECT_LT(right[1], 80);
  EXPECT_EQ(above[2], above[1]);  // grey there
  // The bottom-left arrow points up: red above the cell centre.
  EXPECT_GT(m.image.at<cv::Vec3b>(60 - 12, 20)[2], 200);
  {
    std::ofstream o(csv, std::ios::app);
    o << "0.14,0.015,1.0,0,0\n";  // a seventh cell: no longer a full grid
  }
  EXPECT_THROW(draw_field_map(csv, fo), demix::InputError);
  fo.value.clear();
  EXPECT_THROW(draw_field_map(csv, fo), demix::InputError);
}
