// The chute builder [§2.4]: counts and ⟨f⟩ as asked, no overlaps, everything inside the walls,
// mass fractions as asked, rough layers fixed; and a short run keeps them fixed.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "demix/contact/presets.hpp"
#include "demix/neighbor/verlet_list.hpp"
#include "demix/scenario/chute.hpp"

using namespace demix;

TEST(ChuteBuilder, DensePackingAsAsked) {
  Simulation sim;
  sim.model = make_preset("glass-soft").model;
  ChuteSpec spec;
  spec.depth_x = 0.012;
  spec.length_z = 0.015;
  spec.solids_fraction = 0.60;
  const ChuteInfo info = build_chute(spec, sim, 0);
  const Particles& p = sim.particles;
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
  EXPECT_EQ(info.rough, 2u * static_cast<std::size_t>(std::lround(spec.rough_areal_density * spec.depth_x * spec.length_z)));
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
  sim.dt = 1e-5;
  sim.warn = [](const std::string&) {};
  sim.setup();
  double worst = 0.0;
  for (const ContactRecord& c : sim.contacts()) {
    const double d = 2.0 * (c.id_j < 0 ? p.radius[c.i] : std::min(p.radius[c.i], p.radius[c.j]));
    worst = std::max(worst, c.overlap / d);
  }
  EXPECT_LT(worst, 1e-6);
  // The rough layer does not move.
  const std::int64_t rough_id = p.id[0];
  const Vec3 x0 = p.pos[0];
  ASSERT_FALSE(p.is_free(0));
  sim.run(200);
  EXPECT_EQ(sim.particles.pos[sim.local_index(rough_id)], x0);
}
