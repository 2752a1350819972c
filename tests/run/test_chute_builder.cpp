// The chute builder [§2.4]: counts and ⟨f⟩ as asked (the dissertation's seven cases), no overlaps,
// everything inside the walls, mass fractions as asked, rough layers fixed; and a short run keeps
// them fixed.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "demix/contact/presets.hpp"
#include "demix/core/error.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/neighbor/verlet_list.hpp"
#include "demix/scenario/chute.hpp"

using namespace demix;

TEST(ChuteBuilder, DensePackingAsAsked) {
  System sys;
  EngineOptions opt;
  sys.model = make_preset("glass-soft").model;
  ChuteSpec spec;
  spec.depth_x = 0.012;
  spec.length_z = 0.015;
  spec.solids_fraction = 0.60;
  const ChuteInfo info = build_chute(spec, sys, 0);
  const Particles& p = sys.particles;
  ASSERT_GT(info.flowing, 500u);
  // Realised solids fraction within 2 % of the target (finite counts and polydispersity).
  EXPECT_NEAR(info.solids_fraction / 0.60, 1.0, 0.02);
  // Mass fractions 50/50 within 2 %.
  double mass[2] = {0, 0};
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (p.is_free(i)) mass[p.species[i]] += p.mass[i];
  }
  EXPECT_NEAR(mass[0] / (mass[0] + mass[1]), 0.5, 0.01);
  // Rough spheres: 300 per cm² of wall... 0.3 per mm², fixed, at 1–2 mm from their wall.
  EXPECT_EQ(info.rough,
            2u * static_cast<std::size_t>(std::lround(spec.rough_areal_density * spec.depth_x * spec.length_z)));
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const double wall_gap = 0.5 * spec.width_y - std::fabs(p.pos[i].y);
    if (!p.is_free(i)) {
      EXPECT_EQ(p.inv_mass[i], 0.0);
      EXPECT_GE(wall_gap, spec.rough_offset_min - 1e-12);
      EXPECT_LE(wall_gap, spec.rough_offset_max + 1e-12);
    } else {
      EXPECT_GE(wall_gap, p.radius[i] - 1e-12);  // inside the flat walls
    }
    EXPECT_GE(p.pos[i].x, 0.0);
    EXPECT_LT(p.pos[i].x, spec.depth_x);
    EXPECT_GE(p.pos[i].z, 0.0);
    EXPECT_LT(p.pos[i].z, spec.length_z);
  }
  // No overlap above 1e-6 d, also through the periodic faces.
  opt.dt = 1e-5;
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  double worst = 0.0;
  for (const ContactRecord& c : sim.contacts()) {
    const double d = 2.0 * (c.id_j < 0 ? sim.particles().radius[c.i]
                                       : std::min(sim.particles().radius[c.i], sim.particles().radius[c.j]));
    worst = std::max(worst, c.overlap / d);
  }
  EXPECT_LT(worst, 1e-6);
  // The rough layer does not move.
  const std::int64_t rough_id = sim.particles().id[0];
  const Vec3 x0 = sim.particles().pos[0];
  ASSERT_FALSE(sim.particles().is_free(0));
  sim.run(200);
  EXPECT_EQ(sim.particles().pos[sim.local_index(rough_id)], x0);
}

namespace {

const ChuteFraction kDissertation = ChuteFraction::dissertation, kFreeSlab = ChuteFraction::free_slab;

/// The full-size chute of the dissertation [§2.4]: 40 × 50 × 50 mm (ChuteSpec's defaults), rough
/// walls, 2 and 3 mm glass 50/50 by mass, ±10 %, at system solids fraction ⟨f⟩.
ChuteSpec thesis_chute(double f, ChuteFraction convention) {
  ChuteSpec spec;
  spec.solids_fraction = f;
  spec.fraction = convention;
  return spec;
}

ChuteInfo build_thesis_chute(System& sys, double f, ChuteFraction convention) {
  sys.model = make_preset("thesis-soft").model;
  return build_chute(thesis_chute(f, convention), sys, 0);
}

struct ThesisCase {
  double f;
  long small, large;  ///< flowing 2 mm and 3 mm spheres
};

}  // namespace

// The dissertation's seven chute cases [§2.4]. Published counts: 2976 flowing particles at
// ⟨f⟩ = 0.21 and 8089 at 0.60. No proportional rule gives both; the five cases between follow the
// affine rule through these two (docs/scenarios.md): flowing solid ⟨f⟩ D L (W − 2t) + 2c D L,
// t = 3.606 mm, c = 0.3636 mm, split 50/50 by mass with the mean volume (4/3)π r̄³ (1 + δ²), each
// species rounded. The counts below were computed outside the code (Python, from the formula).
TEST(ChuteBuilder, DissertationCountsForTheSevenCases) {
  const ThesisCase cases[] = {{0.21, 2296, 680},  {0.34, 3611, 1070}, {0.37, 3914, 1160}, {0.41, 4318, 1280},
                              {0.47, 4925, 1459}, {0.55, 5734, 1699}, {0.60, 6240, 1849}};
  const ContactModel model = make_preset("thesis-soft").model;
  for (const ThesisCase& c : cases) {
    SCOPED_TRACE(c.f);
    EXPECT_EQ(chute_flowing_counts(thesis_chute(c.f, kDissertation), model), (std::vector<long>{c.small, c.large}));
  }
  // The builder places them: the published dilute case in full (the dense one is the same code
  // and the slow part of the placement).
  System sys;
  const ChuteInfo info = build_thesis_chute(sys, 0.21, kDissertation);
  EXPECT_EQ(info.flowing, 2976u);  // published
  EXPECT_EQ(info.per_species, (std::vector<std::size_t>{2296, 680}));
  EXPECT_NEAR(info.realised_fraction, 0.21, 0.002);  // the placed radii, in the same convention
  EXPECT_NEAR(info.solids_fraction, 0.2207, 0.002);  // the free slab holds more than ⟨f⟩
  // The rule's constants, from the two counts.
  const ChuteFractionRule rule = dissertation_fraction_rule();
  EXPECT_NEAR(rule.inset, 3.606e-3, 1e-6);
  EXPECT_NEAR(rule.held, 0.3636e-3, 1e-7);
}

// The free-slab convention (⟨f⟩ = flowing solid / D L (W − 2 (offset_max + rough radius))) is
// kept: it agrees with the dissertation at 0.60 and gives 5 % fewer particles at 0.21.
TEST(ChuteBuilder, FreeSlabConventionKept) {
  const ContactModel model = make_preset("thesis-soft").model;
  EXPECT_EQ(chute_flowing_counts(thesis_chute(0.21, kFreeSlab), model), (std::vector<long>{2184, 647}));
  EXPECT_EQ(chute_flowing_counts(thesis_chute(0.60, kFreeSlab), model), (std::vector<long>{6240, 1849}));
  System sys;
  const ChuteInfo info = build_thesis_chute(sys, 0.21, kFreeSlab);
  EXPECT_EQ(info.flowing, 2831u);
  EXPECT_DOUBLE_EQ(info.realised_fraction, info.solids_fraction);
  EXPECT_NEAR(info.solids_fraction, 0.21, 0.002);
}

// The dissertation's rule beyond its box: its fixed point ⟨f⟩ = 0.60, where it meets the free
// slab, holds for every width; both of its terms scale with the wall area D L.
TEST(ChuteBuilder, DissertationRuleInOtherBoxes) {
  const ContactModel model = make_preset("thesis-soft").model;
  for (double width : {0.030, 0.050, 0.080}) {
    SCOPED_TRACE(width);
    ChuteSpec spec = thesis_chute(0.60, kDissertation);
    spec.depth_x = 0.020;
    spec.length_z = 0.025;
    spec.width_y = width;
    const double solid = chute_solid_volume(spec);
    EXPECT_NEAR(solid / (0.60 * spec.depth_x * spec.length_z * 2.0 * spec.free_half_width()), 1.0, 1e-4);
    EXPECT_NEAR(chute_fraction_of(spec, solid), 0.60, 1e-12);
    const std::vector<long> d = chute_flowing_counts(spec, model);
    spec.fraction = kFreeSlab;
    EXPECT_EQ(d, chute_flowing_counts(spec, model));
  }
  // A quarter of the wall area, a quarter of the particles (to the rounding of each species).
  ChuteSpec quarter = thesis_chute(0.21, kDissertation);
  quarter.depth_x = 0.020;
  quarter.length_z = 0.025;
  const std::vector<long> q = chute_flowing_counts(quarter, model);
  EXPECT_NEAR(static_cast<double>(q[0]), 2296 / 4.0, 0.5);
  EXPECT_NEAR(static_cast<double>(q[1]), 680 / 4.0, 0.5);
  // A box too narrow for the dissertation's slab is refused, naming the other convention; the
  // free slab still counts it.
  ChuteSpec narrow = thesis_chute(0.3, kDissertation);
  narrow.width_y = 0.007;
  narrow.rough_offset_max = narrow.rough_offset_min = 0.0;
  narrow.rough_diameter = 1e-4;
  try {
    (void)chute_flowing_counts(narrow, model);
    ADD_FAILURE() << "a 7 mm chute was accepted for the dissertation's convention";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("free_slab"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::isnan(chute_fraction_of(narrow, 1e-6)));
  narrow.fraction = kFreeSlab;
  EXPECT_GT(chute_flowing_counts(narrow, model)[0], 0);
}
