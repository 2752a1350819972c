// Time windows → space–time map (docs/analysis.md "Space–time maps"): the rows of each window
// equal the profiles [3.16]–[3.22] of a single-window run on the same frames; windows without a
// frame are skipped; frames on an edge open the later window.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "demix/analysis/profiles.hpp"
#include "demix/core/error.hpp"

using demix::Vec3;
using namespace demix::analysis;

namespace {

/// Two species in a periodic box 0.02 m wide along y; frames every 0.1 s from 0 to 0.9 s, with
/// positions and velocities that change from frame to frame (a drift that grows with time).
Dataset drifting(std::vector<double> times) {
  Dataset d;
  d.species_names = {"small", "large"};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 0.02), N(-1.0, 1.0);
  for (double t : times) {
    Frame f;
    f.time = t;
    for (int i = 0; i < 60; ++i) {
      f.id.push_back(i);
      f.species.push_back(i % 2);
      f.motion.push_back(-1);
      f.radius.push_back(i % 2 ? 1.5e-3 : 1.0e-3);
      f.pos.push_back({U(rng), U(rng), U(rng)});
      f.vel.push_back({t + 0.1 * N(rng), 0.2 * N(rng), -t * t + 0.05 * N(rng)});
      f.omega.push_back({});
    }
    d.frames.push_back(f);
  }
  return d;
}

ProfileOptions slabs() {
  ProfileOptions o;
  o.bins.axis = Axis::y;
  o.bins.n = 5;
  o.bins.lo = 0.0;
  o.bins.hi = 0.02;
  o.bins.periodic = true;
  o.bins.period_lo = 0.0;
  o.bins.period = 0.02;
  o.bins.extent = 0.02 * 0.02;
  return o;
}

/// Compares `map` rows [row0, row0 + n) (after the leading t) with a single-window table; NaN = NaN.
void expect_rows_equal(const Table& map, std::size_t row0, const Table& single, double t) {
  ASSERT_EQ(map.head.size(), single.head.size() + 1);
  for (std::size_t r = 0; r < single.rows.size(); ++r) {
    const auto& a = map.rows[row0 + r];
    const auto& b = single.rows[r];
    EXPECT_EQ(a[0], t);
    for (std::size_t c = 0; c < b.size(); ++c) {
      if (std::isnan(b[c])) {
        EXPECT_TRUE(std::isnan(a[c + 1])) << single.head[c];
      } else {
        EXPECT_EQ(a[c + 1], b[c]) << single.head[c] << " row " << r;
      }
    }
  }
}

}  // namespace

TEST(Windows, EdgesAndCentres) {
  const Dataset d = drifting({0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9});
  const auto w = time_windows(d, -INFINITY, INFINITY, 0.25);
  ASSERT_EQ(w.size(), 4u);  // [0, 0.25) [0.25, 0.5) [0.5, 0.75) [0.75, 1.0]: 0.9 is in the last
  EXPECT_DOUBLE_EQ(w[0].centre, 0.125);
  EXPECT_DOUBLE_EQ(w[3].centre, 0.875);
  EXPECT_TRUE(w[3].last);
  EXPECT_FALSE(w[2].last);
  // An exact multiple (0.9/0.3 = 3.0000000000000004 in floating point: still 3 windows); the
  // frames at the edges 0.3 and 0.6 open the later window.
  const auto w3 = time_windows(d, -INFINITY, INFINITY, 0.3);
  ASSERT_EQ(w3.size(), 3u);
  std::vector<int> count(3, 0);
  for (const Frame& f : d.frames)
    for (std::size_t k = 0; k < 3; ++k)
      if (f.time >= w3[k].from && (w3[k].last ? f.time <= w3[k].to : f.time < w3[k].to)) ++count[k];
  EXPECT_EQ(count, (std::vector<int>{3, 3, 4}));  // {0, .1, .2} {.3, .4, .5} {.6, .7, .8, .9}
  EXPECT_THROW(time_windows(d, -INFINITY, INFINITY, 0.0), demix::InputError);
  EXPECT_THROW(time_windows(d, -INFINITY, INFINITY, -1.0), demix::InputError);
}

TEST(Windows, MapRowsEqualSingleWindowRuns) {
  const Dataset d = drifting({0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9});
  ProfileOptions o = slabs();
  std::ostringstream notes;
  const Table map = window_map(d, o, 0.25, notes);
  EXPECT_EQ(notes.str(), "");
  ASSERT_EQ(map.rows.size(), 4u * 5u);
  EXPECT_EQ(map.head[0], "t");
  EXPECT_EQ(map.head[1], "bin_lo");
  // Window k as a single run: --from e_k --to (just below e_{k+1}); the last one closed.
  const double edges[5] = {0.0, 0.25, 0.5, 0.75, 0.9};
  for (std::size_t k = 0; k < 4; ++k) {
    ProfileOptions ok = o;
    ok.t_from = edges[k];
    ok.t_to = k == 3 ? edges[4] : edges[k + 1] - 1e-6;
    const Profiles p = compute_profiles(d, ok);
    EXPECT_EQ(p.frames, k == 3 ? 2 : (k == 1 ? 2 : 3));  // {0,.1,.2} {.3,.4} {.5,.6,.7} {.8,.9}
    expect_rows_equal(map, 5 * k, profile_table(p), 0.125 + 0.25 * static_cast<double>(k));
  }
  // The windows differ (the drift grows with time), so a map is not one profile repeated.
  const std::size_t u_mix = 1 + 3 + 1 + 2 + 2;  // t, bin_lo/hi/center, f_mix, f_s, phi_s → u_mix
  ASSERT_EQ(map.head[u_mix], "u_mix");
  EXPECT_GT(map.rows[15][u_mix] - map.rows[0][u_mix], 0.5);
}

TEST(Windows, EmptyWindowsSkippedWithANote) {
  // A gap between 0.2 and 0.8: the windows [0.25, 0.5) and [0.5, 0.75) have no frame.
  const Dataset d = drifting({0.0, 0.1, 0.2, 0.8, 0.9});
  std::ostringstream notes;
  const Table map = window_map(d, slabs(), 0.25, notes);
  ASSERT_EQ(map.rows.size(), 2u * 5u);
  EXPECT_EQ(map.rows[0][0], 0.125);
  EXPECT_EQ(map.rows[5][0], 0.875);
  EXPECT_NE(notes.str().find("window 0.25 <= t < 0.5 s has no frame; skipped"), std::string::npos) << notes.str();
  EXPECT_NE(notes.str().find("window 0.5 <= t < 0.75 s has no frame"), std::string::npos) << notes.str();
  // --from/--to restrict the span; no frame at all is an error.
  ProfileOptions o = slabs();
  o.t_from = 0.3;
  o.t_to = 0.7;
  EXPECT_THROW(window_map(d, o, 0.1, notes), demix::InputError);
}

TEST(Windows, SpeciesMissingInAWindowKeepsTheColumns) {
  Dataset d = drifting({0.0, 0.1, 0.5, 0.6});
  // No large particle in the first window: its columns are still there (f = 0, means nan).
  for (std::size_t fi = 0; fi < 2; ++fi) {
    Frame& f = d.frames[fi];
    for (std::size_t i = 0; i < f.size(); ++i) f.species[i] = 0;
  }
  std::ostringstream notes;
  const Table map = window_map(d, slabs(), 0.4, notes);
  ASSERT_EQ(map.rows.size(), 2u * 5u);
  const auto it = std::find(map.head.begin(), map.head.end(), "f_large");
  ASSERT_NE(it, map.head.end());
  const auto c = static_cast<std::size_t>(it - map.head.begin());
  EXPECT_EQ(map.rows[0][c], 0.0);
  EXPECT_GT(map.rows[5][c], 0.0);
}
