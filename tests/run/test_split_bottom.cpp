// The split-bottom builders [§2.1–2.3] and the PlaneRegion of the split base: counts and fill as
// asked, no initial overlaps, everything inside the walls, mass fractions as asked, glued layers
// prescribed and moving with their motion; the sector's base velocity is Ω r and a particle
// crossing a sector face keeps its cylindrical velocity components.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

#include "demix/contact/presets.hpp"
#include "demix/core/error.hpp"
#include "demix/scenario/filling.hpp"
#include "demix/scenario/split_bottom.hpp"

using namespace demix;

namespace {

constexpr double kPi = std::numbers::pi;

/// Largest overlap over all contacts (pairs and walls) divided by the smaller diameter.
double worst_relative_overlap(const Simulation& sim) {
  double worst = 0.0;
  const Particles& p = sim.particles();
  for (const ContactRecord& c : sim.contacts()) {
    const double d = 2.0 * (c.id_j < 0 ? p.radius[c.i] : std::min(p.radius[c.i], p.radius[c.j]));
    worst = std::max(worst, c.overlap / d);
  }
  return worst;
}

/// Expected flowing count for a 50/50-by-mass mixture of one density, solids volume `solid`.
double expected_count(const ContactModel& m, double solid) {
  double per_solid = 0.0;
  for (int s = 0; s < 2; ++s) {
    const Species& sp = m.species[static_cast<std::size_t>(s)];
    const double R = sp.mean_radius();
    per_solid += 0.5 / (4.0 / 3.0 * kPi * R * R * R * (1.0 + sp.polydispersity * sp.polydispersity));
  }
  return solid * per_solid;
}

double large_mass_fraction(const Particles& p) {
  double m[2] = {0, 0};
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (p.is_free(i)) m[p.species[i]] += p.mass[i];
  }
  return m[1] / (m[0] + m[1]);
}

void quiet(EngineOptions& opt) {
  opt.dt = 1e-5;
  opt.threads = 1;  // small systems: one thread is faster, and CI has two cores
  opt.warn = [](const std::string&) {};
}

double u_theta(const Vec3& x, const Vec3& v) { return (x.x * v.y - x.y * v.x) / std::hypot(x.x, x.y); }
double v_r(const Vec3& x, const Vec3& v) { return (x.x * v.x + x.y * v.y) / std::hypot(x.x, x.y); }

}  // namespace

TEST(PlaneRegion, SplitBaseTouchesOnlyWhereItExists) {
  PlaneWall minus{{0, 0, 0}, {0, 0, 1}, 0, -1, "base y<0", PlaneRegion::band({0, 1, 0}, -1e9, 0.0)};
  PlaneWall plus{{0, 0, 0}, {0, 0, 1}, 0, -1, "base y>0", PlaneRegion::band({0, 1, 0}, 0.0, 1e9)};
  const double r = 1e-3;
  const Vec3 left{0.3, -2e-3, 0.9e-3}, right{0.3, 2e-3, 0.9e-3};
  EXPECT_NEAR(wall_contact(minus, left, r).overlap, 0.1e-3, 1e-15);
  EXPECT_LT(wall_contact(plus, left, r).overlap, 0.0);
  EXPECT_LT(wall_contact(minus, right, r).overlap, 0.0);
  EXPECT_NEAR(wall_contact(plus, right, r).overlap, 0.1e-3, 1e-15);
  // The band is measured from the wall's point: a wall translated along x keeps its band.
  minus.point = {5.0, 0, 0};
  EXPECT_NEAR(wall_contact(minus, left, r).overlap, 0.1e-3, 1e-15);
  // Exactly one half owns a point on the split line.
  const Vec3 on_line{0.0, 0.0, 0.5e-3};
  EXPECT_EQ((wall_contact(minus, on_line, r).overlap > 0) + (wall_contact(plus, on_line, r).overlap > 0), 1);
  // Annulus: r_min <= r < r_max about the wall's point.
  const PlaneWall disk{{0, 0, 0}, {0, 0, 1}, 0, -1, "disk", PlaneRegion::annulus(0.0, 0.121)};
  const PlaneWall ring{{0, 0, 0}, {0, 0, 1}, 0, -1, "ring", PlaneRegion::annulus(0.121, 1e9)};
  const Vec3 in{0.08, 0.08, 0.5e-3}, out{0.1, 0.1, 0.5e-3};  // r = 0.113, 0.141
  EXPECT_GT(wall_contact(disk, in, r).overlap, 0.0);
  EXPECT_LT(wall_contact(ring, in, r).overlap, 0.0);
  EXPECT_LT(wall_contact(disk, out, r).overlap, 0.0);
  EXPECT_GT(wall_contact(ring, out, r).overlap, 0.0);
  // Far from the plane: no contact either way.
  EXPECT_LT(wall_contact(disk, Vec3{0.01, 0, 0.01}, r).overlap, 0.0);
}

TEST(ParallelSplitBottom, BuiltAsAskedAndHalvesMoveApart) {
  System sys;
  EngineOptions opt;
  sys.model = make_preset("thesis-hard").model;
  ParallelSplitBottomSpec spec;  // the dissertation's 21 × 50 mm cross-section, thinner fill
  spec.fill.height = 0.012;
  const SplitBottomInfo info = build_parallel_split_bottom(spec, sys, 0);
  const Particles& p = sys.particles;
  // Counts: the settled fill of 0.6 between the glued layer's top (2 mm) and H, within rounding.
  const double solid = 0.6 * 0.021 * 0.050 * (0.012 - 0.002);
  EXPECT_NEAR(static_cast<double>(info.flowing), expected_count(sys.model, solid), 2.0);
  ASSERT_GT(info.flowing, 700u);
  EXPECT_NEAR(large_mass_fraction(p), 0.5, 0.02);
  // Glued beads: 0.6 of the base area outside the groove along the split (half-width
  // 2 sqrt(r R_max) for the mean bead, r = 0.875 mm, R_max = 1.65 mm) in beads of 1.5–2 mm,
  // prescribed, on the base, each in the motion group of its half.
  const double mean_disk = kPi * (0.75e-3 * 0.75e-3 + 0.75e-3 * 1e-3 + 1e-3 * 1e-3) / 3.0;
  const double groove = 2.0 * 2.0 * std::sqrt(0.875e-3 * 1.65e-3) * 0.021;
  EXPECT_NEAR(static_cast<double>(info.glued), 0.6 * (0.021 * 0.050 - groove) / mean_disk, 1.0);
  ASSERT_EQ(sys.motions.size(), 2u);
  EXPECT_GT(info.glued_per_motion[0], 100u);
  EXPECT_GT(info.glued_per_motion[1], 100u);
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const double r = p.radius[i];
    EXPECT_GE(p.pos[i].x, 0.0);
    EXPECT_LT(p.pos[i].x, 0.021);
    EXPECT_LE(std::fabs(p.pos[i].y), 0.025 - r + 1e-12);
    if (!p.is_free(i)) {
      EXPECT_EQ(p.inv_mass[i], 0.0);
      EXPECT_EQ(p.motion[i], p.pos[i].y < 0 ? 0 : 1);
      EXPECT_DOUBLE_EQ(p.pos[i].z, r);
      EXPECT_GE(2.0 * r, 1.5e-3 - 1e-12);
      EXPECT_LE(2.0 * r, 2.0e-3 + 1e-12);
    } else {
      EXPECT_GE(p.pos[i].z, 0.002 + r - 1e-12);
      EXPECT_LE(p.pos[i].z, info.pour_top - r + 1e-12);
    }
  }
  // The realised pour is the loose 0.45 asked.
  EXPECT_NEAR(info.pour_solids_fraction, 0.45, 0.01);
  // No overlap above 1e-6 d, also through the periodic faces and with the glued beads.
  opt.dt = 1e-6;
  opt.threads = 1;
  opt.expected_impact_speed = 0.05;  // the shear's impacts (the dissertation's dt resolves 9 steps there)
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  EXPECT_LT(worst_relative_overlap(sim), 1e-6);
  // The glued halves and their side walls move at ∓V_s x̂.
  std::size_t km = 0, kp = 0;  // (setup() reorders the particles: find them by id afterwards)
  while (sim.particles().pos[km].y >= 0 || sim.particles().is_free(km)) ++km;
  while (sim.particles().pos[kp].y < 0 || sim.particles().is_free(kp)) ++kp;
  const std::int64_t id_minus = sim.particles().id[km], id_plus = sim.particles().id[kp];
  const Vec3 xm = sim.particles().pos[km], xp = sim.particles().pos[kp];
  sim.run(100);
  const double t = sim.time();
  const long im = sim.local_index(id_minus), ip = sim.local_index(id_plus);
  EXPECT_NEAR(sim.particles().vel[static_cast<std::size_t>(im)].x, -0.01, 1e-15);
  EXPECT_NEAR(sim.particles().vel[static_cast<std::size_t>(ip)].x, 0.01, 1e-15);
  auto unwrap = [](double dx) { return dx - 0.021 * std::round(dx / 0.021); };
  EXPECT_NEAR(unwrap(sim.particles().pos[static_cast<std::size_t>(im)].x - xm.x), -0.01 * t, 1e-12);
  EXPECT_NEAR(unwrap(sim.particles().pos[static_cast<std::size_t>(ip)].x - xp.x), 0.01 * t, 1e-12);
  EXPECT_EQ(sim.walls().planes[2].motion, 0);  // side wall y-
  EXPECT_EQ(sim.walls().planes[3].motion, 1);  // side wall y+
  EXPECT_NEAR(sim.walls().planes[3].point.x, 0.01 * t, 1e-12);
}

namespace {

/// Glued beads of the two halves that would overlap as the halves slide past each other: the
/// pair's smallest distance over every relative shift along the motion (x for the parallel cell,
/// θ for the circular one) is its distance across the motion, sqrt(Δs² + Δz²), with s = y or ρ.
/// Returns the number of such pairs and the deepest of those overlaps over the smaller radius.
std::pair<int, double> glued_halves_that_meet(const Particles& p, double (*across)(const Vec3&)) {
  int meet = 0;
  double deepest = 0.0;
  for (std::size_t a = 0; a < p.n_owned; ++a) {
    if (p.is_free(a) || p.motion[a] != 0) continue;
    for (std::size_t b = 0; b < p.n_owned; ++b) {
      if (p.is_free(b) || p.motion[b] != 1) continue;
      const double d = std::hypot(across(p.pos[b]) - across(p.pos[a]), p.pos[b].z - p.pos[a].z);
      const double overlap = p.radius[a] + p.radius[b] - d;
      if (overlap > 1e-12) {
        ++meet;
        deepest = std::max(deepest, overlap / std::min(p.radius[a], p.radius[b]));
      }
    }
  }
  return {meet, deepest};
}

double across_y(const Vec3& x) { return x.y; }
double across_rho(const Vec3& x) { return std::hypot(x.x, x.y); }

}  // namespace

/// The split-side reach of the glued beads on the base: where a grain of radius R resting on the
/// base (centre at height R) can touch a bead (centre at height r, in contact at distance r + R)
/// lies within 2 sqrt(r R) of the bead's centre across the split. Returns the gap between the
/// reaches of the two halves (> 0: no grain on the base can touch beads of both at once).
double gap_between_reaches(const Particles& p, double grain_radius, double (*across)(const Vec3&), double split) {
  double reach_lo = -1e9, reach_hi = 1e9;  // highest reach of half 0, lowest of half 1
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (p.is_free(i)) continue;
    const double s = across(p.pos[i]) - split, reach = 2.0 * std::sqrt(p.radius[i] * grain_radius);
    if (p.motion[i] == 0) reach_lo = std::max(reach_lo, s + reach);
    if (p.motion[i] == 1) reach_hi = std::min(reach_hi, s - reach);
  }
  return reach_hi - reach_lo;
}

TEST(ParallelSplitBottom, GluedLayerLeavesAGrooveAtTheSplit) {
  // Each half's glued beads are fixed to its base. None may reach over the split y = 0, or the
  // halves' beads pass through each other (prescribed pairs never interact); and no grain resting
  // on the base may touch beads of both halves at once, or friction locks it there while the
  // halves close the gap around it (docs/validation.md, "Split-bottom glued layer at the split").
  System sys;
  EngineOptions opt;
  sys.model = make_preset("thesis-soft").model;
  ParallelSplitBottomSpec spec;  // the dissertation's cross-section and glued layer
  spec.fill.height = 0.006;
  const SplitBottomInfo info = build_parallel_split_bottom(spec, sys, 0);
  const Particles& p = sys.particles;
  const double grain = 1.65e-3;  // the largest flowing radius: 3 mm + 10 %
  std::size_t reach_over = 0, near_groove = 0;
  double closest = 1.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (p.is_free(i)) continue;
    const double y = std::fabs(p.pos[i].y), clearance = 2.0 * std::sqrt(p.radius[i] * grain);
    reach_over += y < p.radius[i] - 1e-12;
    near_groove += y < clearance + 0.5e-3;
    closest = std::min(closest, y - clearance);
    EXPECT_EQ(p.motion[i], p.pos[i].y < 0 ? 0 : 1);
  }
  EXPECT_EQ(reach_over, 0u);
  EXPECT_GE(closest, -1e-12);
  EXPECT_GT(near_groove, 5u);  // the layer runs up to the groove on both sides
  const auto [meet, deepest] = glued_halves_that_meet(p, across_y);
  EXPECT_EQ(meet, 0) << "deepest overlap " << deepest << " of a radius";
  EXPECT_GE(gap_between_reaches(p, grain, across_y, 0.0), -1e-12);
  // Outside the groove (the strip of a mean 1.75 mm bead's clearance) the base is covered at the
  // area fraction asked, 0.6; both halves alike.
  const double mean_disk = kPi * (0.75e-3 * 0.75e-3 + 0.75e-3 * 1e-3 + 1e-3 * 1e-3) / 3.0;
  const double groove = 2.0 * 2.0 * std::sqrt(0.875e-3 * grain) * 0.021;
  EXPECT_NEAR(static_cast<double>(info.glued), 0.6 * (0.021 * 0.050 - groove) / mean_disk, 1.0);
  EXPECT_NEAR(static_cast<double>(info.glued_per_motion[0]), static_cast<double>(info.glued_per_motion[1]),
              0.15 * static_cast<double>(info.glued));

  // Without the groove the beads reach up to the split but still never over it.
  System bare;
  bare.model = make_preset("thesis-soft").model;
  spec.glued.split_groove = false;
  build_parallel_split_bottom(spec, bare, 0);
  std::size_t at_split = 0;
  for (std::size_t i = 0; i < bare.particles.n_owned; ++i) {
    if (bare.particles.is_free(i)) continue;
    const double y = std::fabs(bare.particles.pos[i].y), r = bare.particles.radius[i];
    EXPECT_GE(y, r - 1e-12);
    at_split += y < r + 0.3e-3;
  }
  EXPECT_GT(at_split, 3u);
  EXPECT_EQ(glued_halves_that_meet(bare.particles, across_y).first, 0);
}

TEST(CircularSplitBottom, GluedLayerLeavesAGrooveAtTheSplit) {
  // The same at the circle r = R_s between the rotating inner base and the fixed outer one.
  System sys;
  EngineOptions opt;
  sys.model = make_preset("thesis-soft").model;
  CircularSplitBottomSpec spec;
  spec.sector_angle = 0.2;
  spec.fill.height = 0.006;
  build_circular_split_bottom(spec, sys, 0);
  const Particles& p = sys.particles;
  std::size_t reach_over = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (p.is_free(i)) continue;
    const double rho = across_rho(p.pos[i]);
    reach_over += std::fabs(rho - spec.r_split) < p.radius[i] - 1e-12;
    EXPECT_EQ(p.motion[i], rho < spec.r_split ? 0 : 1);
  }
  EXPECT_EQ(reach_over, 0u);
  const auto [meet, deepest] = glued_halves_that_meet(p, across_rho);
  EXPECT_EQ(meet, 0) << "deepest overlap " << deepest << " of a radius";
  EXPECT_GE(gap_between_reaches(p, 1.65e-3, across_rho, spec.r_split), -1e-12);
  // A half too narrow for beads outside the groove is refused, not left bare.
  System narrow;
  narrow.model = make_preset("thesis-soft").model;
  spec.r_inner = 0.118;  // 3 mm of inner base: no room beyond the 2.6 mm clearance + 1 mm radius
  EXPECT_THROW(build_circular_split_bottom(spec, narrow, 0), InputError);
  System bare;
  bare.model = make_preset("thesis-soft").model;
  spec.glued.split_groove = false;
  EXPECT_NO_THROW(build_circular_split_bottom(spec, bare, 0));
}

/// A grain of radius R resting on the base at the split between a glued bead of each half
/// (radius 0.85 mm, centres at ±offset across the split, 2.5 mm upstream and downstream), the
/// beads converging at 2 V_s until they have passed. Returns the grain's peak overlap over R and
/// sets `rise` to its highest lift off the base.
double wedge_peak(double offset, double friction, double speed, double& rise) {
  System sys;
  EngineOptions opt;
  sys.model = make_preset("thesis-soft").model;
  for (PairOverride& o : sys.model.overrides) o.mu = friction;
  for (Material& m : sys.model.materials) m.friction = friction;
  sys.model.species.push_back({"glued", 0, 1.7e-3, 0.0});
  sys.model.build();
  const double L = 0.010, inf = 1e300, rb = 0.85e-3, R = 0.96e-3;
  sys.domain.periodic = {true, false, false};
  sys.domain.lo = {0, -0.005, 0};
  sys.domain.hi = {L, 0.005, 0.02};
  sys.motions = {Motion::translating({-speed, 0, 0}), Motion::translating({speed, 0, 0})};
  const Vec3 ey{0, 1, 0};
  sys.walls.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0, 0, "base y<0", PlaneRegion::band(ey, -inf, 0.0)});
  sys.walls.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0, 1, "base y>0", PlaneRegion::band(ey, 0.0, inf)});
  sys.gravity = {0, 0, -9.81};
  sys.particles.add(0, 2, rb, sphere_mass(2520, rb), {0.5 * L + 2.5e-3, -offset, rb}, {}, {}, 0);
  sys.particles.add(1, 2, rb, sphere_mass(2520, rb), {0.5 * L - 2.5e-3, offset, rb}, {}, {}, 1);
  sys.particles.add(2, 0, R, sphere_mass(2520, R), {0.5 * L, 0.0, R});
  quiet(opt);
  opt.max_overlap_fraction = 0.0;  // the squeeze itself is measured, past the engine's limit of 0.5 R
  Simulation sim(std::move(sys), opt);
  sim.setup();
  double peak = 0.0;
  rise = 0.0;
  const long steps = std::lround(5e-3 / speed / sim.dt());  // each bead travels 5 mm: past the grain
  for (long k = 0; k < steps; ++k) {
    sim.step();
    const Particles& P = sim.particles();
    const std::size_t g = static_cast<std::size_t>(sim.local_index(2));
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.id[i] != 2) peak = std::max(peak, (P.radius[i] + R - norm(P.pos[i] - P.pos[g])) / R);
    }
    rise = std::max(rise, P.pos[g].z - R);
  }
  return peak;
}

TEST(SplitBottomMechanism, GrainOnTheBaseBetweenBeadsOfBothHalvesIsLockedAndSqueezed) {
  // Within reach of both beads (offset 1.25 mm < 2 sqrt(r R) = 1.81 mm) the contact normals tilt
  // by only asin((R − r)/(R + r)) ≈ 3° above the horizontal; with μ = 0.4 (friction angle 22°)
  // friction holds the grain on the base and the beads close in on it kinematically: with the
  // soft contacts of Table 3.2 the overlap reaches most of its radius, at the thesis' V_s = 0.01
  // m/s as at 0.05 (it is set by the beads' travel, not their speed).
  for (double v : {0.01, 0.05}) {
    double rise = 0.0;
    const double locked = wedge_peak(1.25e-3, 0.4, v, rise);
    std::printf("V_s = %.2f m/s, mu = 0.4: peak overlap %.3f R, rise %.3f mm\n", v, locked, rise * 1e3);
    EXPECT_GT(locked, 0.4) << v;
    EXPECT_LT(rise, 0.1e-3) << v;  // it never left the base
  }
  // Without friction nothing holds it: it is pushed up and out at a small overlap.
  double rise = 0.0;
  const double frictionless = wedge_peak(1.25e-3, 0.0, 0.05, rise);
  std::printf("mu = 0: peak overlap %.3f R, rise %.3f mm\n", frictionless, rise * 1e3);
  EXPECT_LT(frictionless, 0.05);
  EXPECT_GT(rise, 1e-3);
  // Beads at the groove's clearance (1.85 mm > 1.81 mm) never touch the grain.
  EXPECT_EQ(wedge_peak(1.85e-3, 0.4, 0.05, rise), 0.0);
}

TEST(ParallelSplitBottom, InitialConditionsTwoAndThree) {
  for (InitialCondition ic : {InitialCondition::overburden, InitialCondition::layered}) {
    System sys;
    EngineOptions opt;
    sys.model = make_preset("glass-soft").model;
    ParallelSplitBottomSpec spec;
    spec.length_x = 0.015;
    spec.width_y = 0.020;
    spec.fill.height = 0.014;
    spec.fill.initial_condition = ic;
    spec.fill.overburden = 0.004;
    spec.fill.mixed_layer = 0.004;
    const SplitBottomInfo info = build_parallel_split_bottom(spec, sys, 0);
    const Particles& p = sys.particles;
    // The boundary between the layers, in the loose pour's coordinates.
    const double stretch = spec.fill.solids_fraction / spec.fill.pour_solids_fraction;
    const double z_b = 0.002 + (0.014 - 0.004 - 0.002) * stretch;
    const double area = 0.015 * 0.020;
    const double rho = 2520.0;
    // Expected large-species mass fraction of the 12 mm above the glued layer: II, a 50/50
    // mixture (8 mm) under pure large (4 mm); III, pure small (8 mm) under a 50/50 mixture (4 mm).
    const double expected = ic == InitialCondition::overburden ? (0.5 * 8.0 + 4.0) / 12.0 : (0.5 * 4.0) / 12.0;
    EXPECT_NEAR(large_mass_fraction(p), expected, 0.03) << static_cast<int>(ic);
    double solid = 0.0;
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      if (!p.is_free(i)) continue;
      solid += p.mass[i] / rho;
      // II: no small particle in the overburden; III: no large one in the sinking base (the
      // relaxation may push a particle by part of a diameter across the boundary).
      if (ic == InitialCondition::overburden && p.species[i] == 0) {
        EXPECT_LT(p.pos[i].z, z_b + 1.5e-3);
      }
      if (ic == InitialCondition::layered && p.species[i] == 1) {
        EXPECT_GT(p.pos[i].z, z_b - 1.5e-3);
      }
    }
    // The whole fill holds the settled solids volume of H − 2 mm over the base.
    EXPECT_NEAR(solid / (0.6 * area * 0.012), 1.0, 0.03);
    EXPECT_EQ(info.flowing, info.per_species[0] + info.per_species[1]);
  }
}

TEST(Filling, SettledFillHasSmallOverlapsAndLittleEnergyThenMotionsStart) {
  System sys;
  EngineOptions opt;
  sys.model = make_preset("glass-soft").model;
  ParallelSplitBottomSpec spec;
  spec.length_x = 0.010;
  spec.width_y = 0.020;
  spec.fill.height = 0.010;
  const SplitBottomInfo info = build_parallel_split_bottom(spec, sys, 0);
  quiet(opt);
  Simulation sim(std::move(sys), opt);
  const Vec3 glued0 = sim.particles().pos[0];
  const std::int64_t glued_id = sim.particles().id[0];
  ASSERT_FALSE(sim.particles().is_free(0));
  SettleSpec st;
  st.kinetic_energy = 1e-10;
  double peak = 0.0;
  const SettleResult r =
      settle(sim, st, [&](const Simulation& s) { peak = std::max(peak, kinetic_energy_per_particle(s)); });
  EXPECT_GE(r.time, st.min_time);
  EXPECT_GT(peak, 100.0 * st.kinetic_energy);  // it really fell
  EXPECT_LT(r.kinetic_energy_per_particle, st.kinetic_energy);
  EXPECT_LT(kinetic_energy_per_particle(sim), st.kinetic_energy);
  EXPECT_LT(worst_relative_overlap(sim), 0.01);
  // The glued beads were held at rest while settling; the fill top is near H.
  EXPECT_EQ(sim.particles().pos[static_cast<std::size_t>(sim.local_index(glued_id))], glued0);
  double top = 0.0;
  for (std::size_t i = 0; i < sim.particles().n_owned; ++i) {
    if (sim.particles().is_free(i)) top = std::max(top, sim.particles().pos[i].z + sim.particles().radius[i]);
  }
  EXPECT_NEAR(top, spec.fill.height, 0.003) << info.flowing << " particles";
  std::printf(
      "%zu particles settled at t = %.3f s: kinetic energy %.3g J per particle, largest overlap %.3g d, top %.2f mm\n",
      info.flowing, r.time, r.kinetic_energy_per_particle, worst_relative_overlap(sim), top * 1e3);
  // Now the boundary motion runs from the settle time.
  EXPECT_DOUBLE_EQ(sim.motions()[0].start_time, r.time);
  sim.run(10);
  const std::size_t g = static_cast<std::size_t>(sim.local_index(glued_id));
  EXPECT_NEAR(sim.particles().vel[g].x, glued0.y < 0 ? -0.01 : 0.01, 1e-15);
}

TEST(CircularSplitBottom, SectorBuiltAsAskedAndBaseRotatesAtOmegaR) {
  System sys;
  EngineOptions opt;
  sys.model = make_preset("thesis-soft").model;
  CircularSplitBottomSpec spec;  // the small cell, a narrow sector, a thin fill
  spec.sector_angle = 0.08;
  spec.fill.height = 0.010;
  const SplitBottomInfo info = build_circular_split_bottom(spec, sys, 0);
  const Particles& p = sys.particles;
  const double area = 0.5 * 0.08 * (0.145 * 0.145 - 0.095 * 0.095);
  EXPECT_NEAR(info.base_area, area, 1e-15);
  EXPECT_NEAR(static_cast<double>(info.flowing), expected_count(sys.model, 0.6 * area * 0.008), 2.0);
  // 2 mm beads at 0.6 of the base outside the groove r = R_s ± 2 sqrt(1 mm × 1.65 mm).
  const double clearance = 2.0 * std::sqrt(1e-3 * 1.65e-3);
  const double groove =
      0.5 * 0.08 * ((0.121 + clearance) * (0.121 + clearance) - (0.121 - clearance) * (0.121 - clearance));
  EXPECT_NEAR(static_cast<double>(info.glued), 0.6 * (area - groove) / (kPi * 1e-6), 1.0);
  EXPECT_NEAR(large_mass_fraction(p), 0.5, 0.03);
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const double rho = std::hypot(p.pos[i].x, p.pos[i].y), th = std::atan2(p.pos[i].y, p.pos[i].x);
    EXPECT_GE(rho, 0.095 + p.radius[i] - 1e-12);
    EXPECT_LE(rho, 0.145 - p.radius[i] + 1e-12);
    EXPECT_GE(th, 0.0);
    EXPECT_LT(th, 0.08);
    if (!p.is_free(i)) {
      EXPECT_EQ(p.motion[i], rho < 0.121 ? 0 : 1);
      EXPECT_DOUBLE_EQ(p.pos[i].z, p.radius[i]);
    }
  }
  quiet(opt);
  Simulation sim(std::move(sys), opt);
  sim.setup();
  EXPECT_LT(worst_relative_overlap(sim), 1e-6);
  sim.run(50);
  // Streamwise velocity of the glued beads: Ω r inside R_s (and no radial or vertical part), 0 outside.
  std::size_t inner = 0;
  for (std::size_t i = 0; i < sim.particles().n_owned; ++i) {
    const Particles& q = sim.particles();
    if (q.is_free(i)) continue;
    const double rho = std::hypot(q.pos[i].x, q.pos[i].y);
    const double expect = rho < 0.121 ? 0.15 * rho : 0.0;
    inner += rho < 0.121;
    EXPECT_NEAR(u_theta(q.pos[i], q.vel[i]), expect, 1e-12);
    EXPECT_NEAR(v_r(q.pos[i], q.vel[i]), 0.0, 1e-12);
    EXPECT_EQ(q.vel[i].z, 0.0);
  }
  EXPECT_GT(inner, 30u);  // 0.47 of the 92 beads lie inside R_s
  // The walls: base split at R_s, inner cylinder rotating with the inner base, outer fixed.
  ASSERT_EQ(sim.walls().cylinders.size(), 2u);
  EXPECT_EQ(sim.walls().cylinders[0].motion, 0);
  EXPECT_EQ(sim.walls().cylinders[1].motion, -1);
  EXPECT_EQ(sim.walls().planes[0].motion, 0);
  EXPECT_EQ(sim.walls().planes[1].motion, -1);
}

TEST(CircularSplitBottom, ParticleCrossingTheSectorFaceKeepsCylindricalComponents) {
  System sys;
  EngineOptions opt;
  sys.model = make_preset("glass-soft").model;
  CircularSplitBottomSpec spec;
  spec.sector_angle = 0.1;
  spec.place_particles = false;
  build_circular_split_bottom(spec, sys, 0);
  sys.gravity = {};
  // One free 2 mm sphere near the face θ = Θ, moving forward (u_θ > 0) and outward.
  const double th0 = 0.095, r0 = 0.120;
  const Vec3 x0{r0 * std::cos(th0), r0 * std::sin(th0), 0.010};
  const Vec3 er{std::cos(th0), std::sin(th0), 0}, et{-std::sin(th0), std::cos(th0), 0};
  const Vec3 v0 = 0.2 * et + 0.01 * er + Vec3{0, 0, 0.003};
  sys.particles.add(0, 0, 1e-3, sphere_mass(2520, 1e-3), x0, v0);
  quiet(opt);
  Simulation sim(std::move(sys), opt);
  sim.setup();
  sim.run(600);  // 6 ms: 1.2 mm along the arc, past the face (0.6 mm away)
  const Vec3 x = sim.particles().pos[0], v = sim.particles().vel[0];
  const double t = sim.time();
  const Vec3 x_ref = x0 + t * v0;  // straight line, unwrapped
  const double th = std::atan2(x.y, x.x), th_ref = std::atan2(x_ref.y, x_ref.x);
  ASSERT_GT(th_ref, 0.1);  // it really crossed
  EXPECT_NEAR(th, th_ref - 0.1, 1e-9);
  EXPECT_NEAR(std::hypot(x.x, x.y), std::hypot(x_ref.x, x_ref.y), 1e-12);
  EXPECT_NEAR(u_theta(x, v), u_theta(x_ref, v0), 1e-9);
  EXPECT_NEAR(v_r(x, v), v_r(x_ref, v0), 1e-9);
  EXPECT_NEAR(v.z, 0.003, 1e-12);
}

TEST(CircularSplitBottom, SphereRestingOnTheRotatingBaseMovesAtOmegaR) {
  System built_sys;
  built_sys.model = make_preset("glass-soft").model;
  CircularSplitBottomSpec spec;
  spec.sector_angle = 0.08;
  spec.fill.height = 0.006;
  build_circular_split_bottom(spec, built_sys, 0);
  // Keep the glued layer, replace the fill by one 3 mm sphere dropped onto the inner base.
  System sys;
  sys.model = built_sys.model;
  sys.walls = built_sys.walls;
  sys.motions = built_sys.motions;
  sys.domain = built_sys.domain;
  sys.gravity = built_sys.gravity;
  for (std::size_t i = 0; i < built_sys.particles.n_owned; ++i) {
    const Particles& q = built_sys.particles;
    if (!q.is_free(i)) sys.particles.add(q.id[i], q.species[i], q.radius[i], q.mass[i], q.pos[i], {}, {}, q.motion[i]);
  }
  const double r0 = 0.105, th0 = 0.04;
  sys.particles.add(1000000, 1, 1.5e-3, sphere_mass(2520, 1.5e-3), {r0 * std::cos(th0), r0 * std::sin(th0), 0.0045});
  EngineOptions opt;
  quiet(opt);
  Simulation sim(std::move(sys), opt);
  SettleSpec st;
  st.kinetic_energy = 1e-12;
  const SettleResult s = settle(sim, st);
  std::printf("settled after %.3f s, %lld steps\n", s.time, static_cast<long long>(s.steps));
  EXPECT_GE(s.time, st.min_time);
  EXPECT_LT(s.kinetic_energy_per_particle, 1e-12);
  EXPECT_DOUBLE_EQ(sim.motions()[0].start_time, s.time);
  // Where it came to rest: in a pocket of the random layer, within a bead or so of where it fell.
  const Vec3 x_rest = sim.particles().pos[static_cast<std::size_t>(sim.local_index(1000000))];
  const double rho_rest = std::hypot(x_rest.x, x_rest.y);
  EXPECT_NEAR(rho_rest, r0, 3e-3);
  sim.run(30000);  // 0.3 s of rotation: about 4.7 mm along the arc, across the sector face
  const std::size_t i = static_cast<std::size_t>(sim.local_index(1000000));
  const Vec3 x = sim.particles().pos[i], v = sim.particles().vel[i];
  const double rho = std::hypot(x.x, x.y);
  std::printf("resting sphere at r = %.2f mm: u_theta / (Omega r) = %.5f, v_r = %.3g m/s\n", rho * 1e3,
              u_theta(x, v) / (0.15 * rho), v_r(x, v));
  EXPECT_NEAR(u_theta(x, v) / (0.15 * rho), 1.0, 0.02);
  EXPECT_NEAR(v_r(x, v), 0.0, 0.02 * 0.15 * rho);
  EXPECT_NEAR(rho, rho_rest, 1e-4);  // carried rigidly: no radial drift while rotating
}

TEST(ExperimentCell, FullCylinderBuiltAsAsked) {
  System sys;
  EngineOptions opt;
  sys.model = make_preset("glass-soft").model;
  ExperimentCellSpec spec;  // a small version of the full container
  spec.r_outer = 0.030;
  spec.r_split = 0.020;
  spec.fill.height = 0.008;
  const SplitBottomInfo info = build_experiment_cell(spec, sys, 0);
  const Particles& p = sys.particles;
  const double area = kPi * 0.030 * 0.030;
  EXPECT_NEAR(static_cast<double>(info.flowing), expected_count(sys.model, 0.6 * area * 0.006), 2.0);
  EXPECT_NEAR(large_mass_fraction(p), 0.5, 0.02);
  EXPECT_FALSE(sys.domain.has_periodicity());
  ASSERT_EQ(sys.walls.cylinders.size(), 1u);  // no inner wall
  EXPECT_NEAR(sys.motions[0].omega, 2 * kPi * 0.01, 1e-15);
  std::size_t inner = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const double rho = std::hypot(p.pos[i].x, p.pos[i].y);
    EXPECT_LE(rho, 0.030 - p.radius[i] + 1e-12);
    if (!p.is_free(i)) {
      EXPECT_EQ(p.motion[i], rho < 0.020 ? 0 : 1);
      inner += rho < 0.020;
    }
  }
  EXPECT_NEAR(static_cast<double>(inner) / static_cast<double>(info.glued), (0.020 * 0.020) / (0.030 * 0.030), 0.05);
  quiet(opt);
  Simulation sim(std::move(sys), opt);
  sim.setup();
  EXPECT_LT(worst_relative_overlap(sim), 1e-6);
}

TEST(SplitBottom, ParticleCountIsExactAndSetsThePourHeight) {
  System sys;
  EngineOptions opt;
  sys.model = make_preset("glass-soft").model;
  ParallelSplitBottomSpec spec;
  spec.length_x = 0.015;
  spec.width_y = 0.020;
  spec.fill.particle_count = 301;
  const SplitBottomInfo info = build_parallel_split_bottom(spec, sys, 0);
  EXPECT_EQ(info.flowing, 301u);
  EXPECT_NEAR(static_cast<double>(info.per_species[0]) / static_cast<double>(info.per_species[1]), 3.375,
              0.05);  // (3/2)³ by number
  // Their settled height above the glued layer at f = 0.6, stretched by 0.6 / 0.45 for the pour.
  double solid = 0.0;
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i) {
    if (sys.particles.is_free(i)) solid += sys.particles.mass[i] / 2520.0;
  }
  EXPECT_NEAR((info.pour_top - 0.002) / (solid / (0.6 * 0.015 * 0.020) * 0.6 / 0.45), 1.0, 0.03);
}

TEST(SplitBottom, BadSpecificationsAreRefused) {
  System sys;
  EngineOptions opt;
  sys.model = make_preset("glass-soft").model;
  CircularSplitBottomSpec narrow;
  narrow.sector_angle = 0.02;  // 1.9 mm of arc at R_i: less than two interaction ranges
  EXPECT_THROW(build_circular_split_bottom(narrow, sys, 0), InputError);
  System sim2;
  sim2.model = make_preset("glass-soft").model;
  ParallelSplitBottomSpec low;
  low.fill.height = 0.003;  // below the glued top + one diameter
  EXPECT_THROW(build_parallel_split_bottom(low, sim2, 0), InputError);
}
