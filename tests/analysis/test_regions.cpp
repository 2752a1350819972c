// `analyze regions` (derived_commands.hpp; docs/analysis.md "Regions and fluxes"): on a lattice
// of equal spheres labelled as two species, the large label moving toward +y in the upper half and
// toward −y in the lower one, every region's solids fraction, concentration and relative flux
// [3.16], [3.20]–[3.22] and their difference are the known ones, per time window; bad regions and
// differences are named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "../support/temp_path.hpp"
#include "demix/analysis/derived_commands.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

using demix::Vec3;
using namespace demix::analysis;

namespace {

constexpr double a = 2e-3;  // lattice spacing = diameter, m
constexpr int NX = 4, NY = 10, NZ = 4;

/// A simple cubic lattice of touching spheres (f = π/6), labels alternating 0 ("s") and 1 ("l");
/// the l spheres move along y at +V above y = 5a and at −V below; one frame per speed.
Dataset lattice(const std::vector<std::pair<double, double>>& time_and_speed) {
  Dataset d;
  d.species_names = {"s", "l"};
  d.box.known = true;
  d.box.lo = {0, 0, 0};
  d.box.hi = {NX * a, NY * a, NZ * a};
  d.box.periodic = {true, false, true};
  for (const auto& [time, V] : time_and_speed) {
    Frame f;
    f.time = time;
    for (int i = 0; i < NX; ++i)
      for (int j = 0; j < NY; ++j)
        for (int k = 0; k < NZ; ++k) {
          const int s = (i + j + k) % 2;
          f.id.push_back((i * NY + j) * NZ + k);
          f.species.push_back(s);
          f.motion.push_back(-1);
          f.radius.push_back(0.5 * a);
          f.pos.push_back({(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a});
          f.vel.push_back({0.0, s == 1 ? (j >= NY / 2 ? V : -V) : 0.0, 0.0});
          f.omega.push_back({});
        }
    d.frames.push_back(f);
  }
  return d;
}

}  // namespace

TEST(Regions, ConcentrationAndFluxOfEachRegionAndTheirDifference) {
  const double V = 0.02;
  const Dataset d = lattice({{0.0, V}, {1.0, 2 * V}});
  const std::filesystem::path out = demix::test_support::unique_temp_path("demix-regions").string() + ".csv";
  DerivedOutput o;
  o.out = out.string();
  RegionsArgs r;
  r.regions = {"low=0,0.01", "up=0.01,0.02"};
  r.differences = {"up-low"};
  r.window = 0.5;
  const std::string line = regions_command(d, o, r);
  EXPECT_NE(line.find("2 regions, 2 windows"), std::string::npos) << line;
  const demix::CsvTable t = demix::CsvTable::read(out.string());  // 10 significant digits
  ASSERT_EQ(t.rows(), 2u);
  const double f = std::numbers::pi / 6.0;
  for (std::size_t w = 0; w < 2; ++w) {
    const double v = static_cast<double>(w + 1) * V;  // the second window's frame moves twice as fast
    // Each half: f_s = f_l = f/2, φ = 1/2, v_mix = ±v/2, so f_l Δv_l = ±f v/4 and f_s Δv_s = ∓f v/4.
    EXPECT_NEAR(t.column("f_mix_up")[w], f, 1e-9);
    EXPECT_NEAR(t.column("f_l_low")[w], 0.5 * f, 1e-9);
    EXPECT_NEAR(t.column("phi_l_up")[w], 0.5, 1e-9);
    EXPECT_NEAR(t.column("flux_l_up")[w], f * v / 4, 1e-11);
    EXPECT_NEAR(t.column("flux_s_up")[w], -f * v / 4, 1e-11);
    EXPECT_NEAR(t.column("flux_l_low")[w], -f * v / 4, 1e-11);
    EXPECT_NEAR(t.column("flux_l_up-low")[w], f * v / 2, 1e-11);  // toward the upper region
    EXPECT_NEAR(t.column("phi_l_up-low")[w], 0.0, 1e-9);
    EXPECT_EQ(t.column("frames")[w], 1.0);
  }
  EXPECT_NEAR(t.column("t")[0], 0.25, 1e-9);
  // A height layer holds the same values (uniform in z), and one window spans both frames.
  r.z_range = {0.0, 2 * a};
  r.window = 0.0;
  regions_command(d, o, r);
  const demix::CsvTable layer = demix::CsvTable::read(out.string());
  ASSERT_EQ(layer.rows(), 1u);
  EXPECT_EQ(layer.column("frames")[0], 2.0);
  EXPECT_NEAR(layer.column("f_mix_low")[0], f, 1e-9);
  EXPECT_NEAR(layer.column("flux_l_up-low")[0], f * 1.5 * V / 2, 1e-11);  // the mean of V and 2V
  std::filesystem::remove(out);
}

TEST(Regions, BadRegionsAndDifferencesAreNamed) {
  auto message = [](const RegionsArgs& r) {
    try {
      check_regions_args(r);
    } catch (const demix::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  RegionsArgs r;
  EXPECT_NE(message(r).find("--region NAME=LO,HI is required"), std::string::npos);
  r.regions = {"walls=0.02,0.01"};
  EXPECT_NE(message(r).find("--region 'walls=0.02,0.01': expected NAME=LO,HI with LO < HI"), std::string::npos);
  r.regions = {"a=0,1", "a=1,2"};
  EXPECT_NE(message(r).find("'a' is named twice"), std::string::npos);
  r.regions = {"a=0,1", "b=1,2"};
  r.differences = {"a-c"};
  EXPECT_NE(message(r).find("--difference 'a-c': 'c' is not a region; allowed: a, b"), std::string::npos);
  r.differences = {"a-b"};
  EXPECT_EQ(message(r), "accepted");
}
