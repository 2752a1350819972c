// Shear-band purging analysis [SPEC §5] on synthetic sequences with a known law, uneven lighting,
// grain texture, pixel noise and a few bad frames; rim detection; the NLS fit on its own.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include "demix/core/error.hpp"
#include "demix/imaging/analysis.hpp"
#include "demix/imaging/calibration.hpp"
#include "demix/imaging/purging_fit.hpp"
#include "support.hpp"

using namespace demix::imaging;
using demix::imaging::SyntheticCell;
using demix::imaging::imgtest::TempDir;

namespace {

AnalysisOptions options_for(const SyntheticCell& c, bool give_calibration) {
  AnalysisOptions o;
  o.r_in_mm = 95.0;
  o.r_out_mm = 135.0;
  o.r_outer_mm = c.r_outer_mm;
  if (give_calibration) {
    o.center_x = c.cx;
    o.center_y = c.cy;
    o.px_per_mm = c.px_per_mm();
  }
  return o;
}

// |fit − truth| < k standard errors (k = 3: the truth is drawn with a random wobble of the zone
// width, so the estimates scatter by their errors; 3σ keeps a correct covariance from failing by
// chance while a biased analysis or a wrong covariance fails).
void expect_within_errors(const PurgingFit& f, const SyntheticCell& c, double k) {
  EXPECT_TRUE(f.covariance_ok);
  EXPECT_TRUE(f.converged) << f.reason;
  EXPECT_EQ(f.reason, "");
  EXPECT_LT(std::abs(f.A0 - c.A0), k * f.A0_err) << "A0 " << f.A0 << " ± " << f.A0_err << " vs " << c.A0;
  EXPECT_LT(std::abs(f.t0 - c.t0), k * f.t0_err) << "t0 " << f.t0 << " ± " << f.t0_err << " vs " << c.t0;
  EXPECT_LT(std::abs(f.td - c.td), k * f.td_err) << "td " << f.td << " ± " << f.td_err << " vs " << c.td;
  // The uncertainties must be informative, not huge.
  EXPECT_LT(f.A0_err, 0.03 * c.A0);
  EXPECT_LT(f.t0_err, 0.15 * c.t0);
  EXPECT_LT(f.td_err, 0.15 * c.td);
}

}  // namespace

TEST(PurgingFit, RecoversLawFromNoisyWidthsWithinErrors) {
  // y = law + N(0, 0.002): the covariance errors must cover the truth, and scale with the noise.
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 0.002);
  int covered = 0, trials = 40;
  double mean_err = 0;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<double> t, y;
    for (int i = 0; i < 50; ++i) {
      t.push_back(i * 1.0);
      const double v = purging_law(i, 0.1, 8.0, 5.0);
      y.push_back(v > 0 ? v + g(rng) : 0.0);
    }
    const PurgingFit f = fit_purging(t, y);
    ASSERT_TRUE(f.covariance_ok);
    ASSERT_TRUE(f.converged) << f.reason;
    if (std::abs(f.A0 - 0.1) < f.A0_err) ++covered;
    mean_err += f.A0_err / trials;
  }
  // One-sigma coverage of a correct covariance is 68 %: expect 50–90 % of 40 trials.
  EXPECT_GE(covered, 20);
  EXPECT_LE(covered, 36);
  // Expected A0 error ≈ σ / sqrt(n_plateau): 0.002 / sqrt(~40) ≈ 3e-4.
  EXPECT_GT(mean_err, 1.5e-4);
  EXPECT_LT(mean_err, 6e-4);
}

// No purging law in the record: a purged zone of constant width from the first frame on (only the
// frame-to-frame wobble), one that creeps by a few per cent of its width, and one that grows
// linearly without levelling off (a rendered run once gave A0 = 129240, t0 = 1.6e7 s,
// td = -1.22 s as a fit: a straight line read as the start of an exponential). The law cannot tell
// its onset, growth time or plateau from these: not a result — converged = false with a reason,
// NaN values and errors, the optimiser's own numbers kept as raw_values.
TEST(PurgingFit, WidthThatDoesNotFollowTheLawIsNotAResult) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.002);
  std::vector<double> t, flat, creep, linear;
  for (int i = 0; i < 45; ++i) {
    t.push_back(i * 1.0);
    flat.push_back(0.08 + g(rng));
    creep.push_back(0.02 + 2e-5 * i + g(rng));
    linear.push_back(0.002 * (i + 1) + g(rng));
  }
  for (const auto* y : {&flat, &creep, &linear}) {
    const PurgingFit f = fit_purging(t, *y);
    std::printf("no purging: raw A0 = %.4g, t0 = %.4g s, td = %.4g s; converged %d: %s\n", f.raw_values[0],
                f.raw_values[1], f.raw_values[2], f.converged, f.reason.c_str());
    EXPECT_FALSE(f.converged);
    EXPECT_NE(f.reason, "");
    EXPECT_TRUE(std::isnan(f.A0) && std::isnan(f.t0) && std::isnan(f.td));
    EXPECT_TRUE(std::isnan(f.A0_err) && std::isnan(f.t0_err) && std::isnan(f.td_err));
  }
}

TEST(PurgingFit, NoZoneIsAnInputError) {
  const std::vector<double> t{0, 1, 2, 3, 4}, y{0, 0, 0, 0, 0};
  EXPECT_THROW(fit_purging(t, y), demix::InputError);
  EXPECT_THROW(fit_purging({0, 1, 2}, {0, 0.1, 0.2}), demix::InputError);
}

TEST(PurgedWidth, InterpolatesCrossings) {
  // A trapezoid: 0 outside [3, 7], 1 inside [4, 6], linear ramps; cutoff 0.5 → crossings 3.5, 6.5.
  std::vector<double> r, p;
  for (int i = 0; i <= 10; ++i) {
    r.push_back(i);
    p.push_back(i <= 3 || i >= 7 ? 0.0 : (i == 4 || i == 5 || i == 6 ? 1.0 : 0.0));
  }
  double c = 0;
  bool clipped = true;
  EXPECT_NEAR(purged_width(r, p, 0.5, 1, c, clipped), 3.0, 1e-12);
  EXPECT_NEAR(c, 5.0, 1e-12);
  EXPECT_FALSE(clipped);
  // Darker zone: same profile inverted.
  for (double& v : p) v = 1.0 - v;
  EXPECT_NEAR(purged_width(r, p, 0.5, -1, c, clipped), 3.0, 1e-12);
  // Nothing passes: zero width.
  for (double& v : p) v = 0.0;
  EXPECT_EQ(purged_width(r, p, 0.5, 1, c, clipped), 0.0);
}

TEST(RimDetection, FindsSyntheticRimWithinOnePixel) {
  std::mt19937 rng(3);
  for (const auto& [cx, cy, rim] : std::vector<std::array<double, 3>>{{203.4, 196.7, 180.0}, {190.2, 207.9, 165.5}}) {
    SyntheticCell c;
    c.cx = cx;
    c.cy = cy;
    c.rim_px = rim;
    const cv::Mat img = synth_frame(c, 20.0, rng);
    const RimDetection d = detect_rim(img);
    std::cout << "rim truth (" << cx << ", " << cy << ", " << rim << ") found (" << d.circle.cx << ", " << d.circle.cy
              << ", " << d.circle.r << "), Hough (" << d.hough.cx << ", " << d.hough.cy << ", " << d.hough.r << "), "
              << d.edge_points << " points, rms " << d.rms_px << " px\n";
    EXPECT_LT(std::abs(d.circle.cx - cx), 1.0);
    EXPECT_LT(std::abs(d.circle.cy - cy), 1.0);
    EXPECT_LT(std::abs(d.circle.r - rim), 1.0);
    EXPECT_GT(d.edge_points, 500);
  }
}

TEST(RimDetection, BlankImageIsAnInputError) {
  const cv::Mat flat(200, 200, CV_32F, cv::Scalar(0.5));
  EXPECT_THROW(detect_rim(flat), demix::InputError);
}

TEST(PurgingAnalysis, RecoversLawUnderUnevenLightingAndNoise) {
  TempDir dir("law");
  const SyntheticCell c;
  write_sequence(c, dir.path(), 45, 1.0, 11);
  const AnalysisResult r = analyze_sequence(list_frames(dir.path(), 1.0), options_for(c, true));
  const PurgingFit& f = r.fit;
  std::cout << "fit: A0 " << f.A0 << " ± " << f.A0_err << " (true " << c.A0 << "), t0 " << f.t0 << " ± " << f.t0_err
            << " (true " << c.t0 << "), td " << f.td << " ± " << f.td_err << " (true " << c.td << "), band centre "
            << r.band_center_mm << " mm (true " << c.band_center_mm << "), rms " << f.rms << "\n";
  EXPECT_EQ(r.frames_used(), 45);
  EXPECT_TRUE(r.skipped.empty());
  expect_within_errors(f, c, 3.0);
  EXPECT_NEAR(r.band_center_mm, c.band_center_mm, 0.3);
  // Lighting is normalised away: before t_d the mixed state reads the same at the inner and outer
  // edges of the annulus (the vignetting alone makes them differ by 13 %, see below).
  auto inner_outer = [](const AnalysisResult& a) {
    double in = 0, out = 0;
    const std::size_t nb = a.radius_mm.size();
    for (std::size_t i = 0; i < 5; ++i) {
      for (std::size_t b = 0; b < 10; ++b) {
        in += a.profiles[i][b];
        out += a.profiles[i][nb - 1 - b];
      }
    }
    return out / in;
  };
  EXPECT_NEAR(inner_outer(r), 1.0, 0.015);
  AnalysisOptions raw = options_for(c, true);
  raw.background = Background::none;
  const AnalysisResult rr = analyze_sequence(list_frames(dir.path(), 1.0), raw);
  EXPECT_LT(inner_outer(rr), 0.9);
}

TEST(PurgingAnalysis, SkipsAndReportsBadFrames) {
  TempDir dir("bad");
  const SyntheticCell c;
  write_sequence(c, dir.path(), 45, 1.0, 12, {2, 30}, {17});
  const AnalysisResult r = analyze_sequence(list_frames(dir.path(), 1.0), options_for(c, true));
  for (const std::string& s : r.skipped) std::cout << "skipped " << s << "\n";
  ASSERT_EQ(r.skipped.size(), 3u);
  EXPECT_FALSE(r.used[2]);
  EXPECT_FALSE(r.used[17]);
  EXPECT_FALSE(r.used[30]);
  EXPECT_EQ(r.frames_used(), 42);
  EXPECT_NE(r.skipped[0].find("frame_002.png"), std::string::npos);
  expect_within_errors(r.fit, c, 3.0);
}

TEST(PurgingAnalysis, CalibrationFromTheRimGivesTheSameFit) {
  TempDir dir("rim");
  const SyntheticCell c;
  write_sequence(c, dir.path(), 45, 1.0, 13);
  const AnalysisResult r = analyze_sequence(list_frames(dir.path(), 1.0), options_for(c, false));
  ASSERT_TRUE(r.calibration.from_rim);
  std::cout << "rim calibration: centre (" << r.calibration.cx << ", " << r.calibration.cy << ") px, "
            << r.calibration.px_per_mm << " px/mm (true " << c.px_per_mm() << "); A0 " << r.fit.A0 << " ± "
            << r.fit.A0_err << ", t0 " << r.fit.t0 << " ± " << r.fit.t0_err << ", td " << r.fit.td << " ± "
            << r.fit.td_err << "\n";
  EXPECT_NEAR(r.calibration.cx, c.cx, 1.0);
  EXPECT_NEAR(r.calibration.cy, c.cy, 1.0);
  EXPECT_NEAR(r.calibration.px_per_mm / c.px_per_mm(), 1.0, 1.0 / c.rim_px);
  expect_within_errors(r.fit, c, 3.0);
}

TEST(PurgingAnalysis, FrameTimesFromAListFile) {
  // Irregular times from a list: frames taken every 1.5 s, the law in seconds.
  TempDir dir("list");
  const SyntheticCell c;
  write_sequence(c, dir.path(), 36, 1.0 / 1.5, 14);
  {
    std::ofstream list(dir / "frames.txt");
    list << "# name time\n";
    for (int i = 0; i < 36; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%03d.png", i);
      list << name << ' ' << 1.5 * i << '\n';
    }
  }
  const AnalysisResult r = analyze_sequence(read_frame_list(dir / "frames.txt"), options_for(c, true));
  EXPECT_DOUBLE_EQ(r.frames.back().time, 52.5);
  expect_within_errors(r.fit, c, 3.0);
}
