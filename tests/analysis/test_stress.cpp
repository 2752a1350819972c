// Contact stress [6.23]–[6.25] of hand-computed configurations; kinetic stress and ψ, R.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "demix/analysis/profiles.hpp"

using demix::Vec3;
using namespace demix::analysis;

namespace {

void add(Frame& f, std::int64_t id, int species, double r, const Vec3& x) {
  f.id.push_back(id);
  f.species.push_back(species);
  f.motion.push_back(-1);
  f.radius.push_back(r);
  f.pos.push_back(x);
  f.vel.push_back({});
  f.omega.push_back({});
}

/// Two spheres i (at the origin) and j pressed together along y with force magnitude P and a
/// tangential force T along z; one bin of volume V holding everything.
Dataset pair(int si, int sj, double P, double T) {
  Dataset d;
  d.species_names = {"s", "l"};
  Frame f;
  const double ri = si ? 1.5e-3 : 1e-3, rj = sj ? 1.5e-3 : 1e-3;
  const double l = ri + rj - 1e-5;  // 10 µm overlap
  add(f, 7, si, ri, {0.01, 0.01, 0.01});
  add(f, 9, sj, rj, {0.01, 0.01 + l, 0.01});
  f.has_contacts = true;
  // Force on i from j: pushes i away from j (−y), plus a tangential part.
  f.contacts.push_back({7, 9, {0, -P, T}, {0, l, 0}, {0.01, 0.01 + ri - 5e-6, 0.01}});
  d.frames.push_back(f);
  return d;
}

ProfileOptions one_bin(StressMethod m) {
  ProfileOptions o;
  o.bins.axis = Axis::y;
  o.bins.n = 1;
  o.bins.lo = 0.0;
  o.bins.hi = 0.02;
  o.bins.extent = 0.02 * 0.02;  // V = 8e-6 m³
  o.method = m;
  return o;
}

}  // namespace

TEST(ContactStress, TwoParticlesHandComputed) {
  const double P = 2.0, T = 0.5, V = 8e-6;
  for (StressMethod m : {StressMethod::branch, StressMethod::point}) {
    // Small–large: σ = −F ⊗ l / V; σ_yy = −(−P)(l)/V = P l/V (compressive positive), half to each.
    {
      const Profiles p = compute_profiles(pair(0, 1, P, T), one_bin(m));
      const double l = 2.5e-3 - 1e-5;
      EXPECT_NEAR(p.mix.sigma_c[0][1], P * l / V, 1e-12);
      EXPECT_NEAR(p.species[0].sigma_c[0][1], 0.5 * P * l / V, 1e-12);
      EXPECT_NEAR(p.species[1].sigma_c[0][1], 0.5 * P * l / V, 1e-12);
      // σ_yz (symmetric part): −(F_y l_z + F_z l_y)/(2V) = −T l/(2V).
      EXPECT_NEAR(p.mix.sigma_c[0][5], -T * l / (2 * V), 1e-12);
      EXPECT_NEAR(p.mix.sigma_c[0][0], 0.0, 1e-15);
      EXPECT_NEAR(p.species[0].psi_c[0], 0.5, 1e-12);  // ψ^{c,s} = σ^{c,s}_yy / σ^c_yy
    }
    // Small–small: all to the small species [6.24]; large–large all to large [6.25].
    {
      const Profiles p = compute_profiles(pair(0, 0, P, T), one_bin(m));
      const double l = 2e-3 - 1e-5;
      ASSERT_EQ(p.species.size(), 1u);
      EXPECT_NEAR(p.species[0].sigma_c[0][1], P * l / V, 1e-12);
      const Profiles q = compute_profiles(pair(1, 1, P, T), one_bin(m));
      EXPECT_NEAR(q.species[0].sigma_c[0][1], P * (3e-3 - 1e-5) / V, 1e-12);
      EXPECT_EQ(q.species[0].name, "l");
    }
  }
}

TEST(ContactStress, BranchSpreadsPointAssigns) {
  // The same small–large contact in three y-bins of 1 mm starting at the centre of i: the branch
  // segment (2.49 mm) lies 1/2.49, 1/2.49 and 0.49/2.49 in them; the contact point (0.995 mm
  // above i) is in the first bin.
  Dataset d = pair(0, 1, 2.0, 0.0);
  ProfileOptions o = one_bin(StressMethod::branch);
  o.bins.n = 3;
  o.bins.lo = 0.01;
  o.bins.hi = 0.013;
  o.bins.extent = 1e-4;
  const double l = 2.49e-3, V = 1e-3 * 1e-4, s = 2.0 * l / V;
  Profiles p = compute_profiles(d, o);
  EXPECT_NEAR(p.mix.sigma_c[0][1], s * 1e-3 / l, 1e-9 * s);
  EXPECT_NEAR(p.mix.sigma_c[1][1], s * 1e-3 / l, 1e-9 * s);
  EXPECT_NEAR(p.mix.sigma_c[2][1], s * 0.49e-3 / l, 1e-9 * s);
  o.method = StressMethod::point;
  p = compute_profiles(d, o);
  EXPECT_NEAR(p.mix.sigma_c[0][1], s, 1e-9 * s);
  EXPECT_EQ(p.mix.sigma_c[1][1], 0.0);
  EXPECT_EQ(p.mix.sigma_c[2][1], 0.0);
}

TEST(ContactStress, WallAndFixedContactsCountForTheFreeSpecies) {
  Dataset d = pair(0, 1, 2.0, 0.0);
  Frame& f = d.frames[0];
  f.motion[1] = 0;                                                                 // j is a rough-wall particle
  f.contacts.push_back({7, -1, {0, 3.0, 0}, {0, -1e-3, 0}, {0.01, 0.009, 0.01}});  // flat wall below i
  const Profiles p = compute_profiles(d, one_bin(StressMethod::branch));
  const double V = 8e-6, l = 2.49e-3;
  const double total = (2.0 * l + 3.0 * 1e-3) / V;
  EXPECT_NEAR(p.mix.sigma_c[0][1], total, 1e-9 * total);
  ASSERT_EQ(p.species.size(), 1u);  // the fixed particle is not averaged
  EXPECT_NEAR(p.species[0].sigma_c[0][1], total, 1e-9 * total);
  EXPECT_NEAR(p.Z[0], 2.0, 1e-15);  // i has two contacts (the fixed particle is not counted)
}

TEST(KineticStress, PerSpeciesAndPartition) {
  // Two species in one bin with velocities ±v along y: ⟨v'v'⟩ = v², σ^k_yy = ρ_m f v².
  Dataset d;
  d.species_names = {"s", "l"};
  Frame f;
  add(f, 0, 0, 1e-3, {0.5, 0.3, 0.5});
  add(f, 1, 0, 1e-3, {0.5, 0.6, 0.5});
  add(f, 2, 1, 1e-3, {0.5, 0.4, 0.5});
  add(f, 3, 1, 1e-3, {0.5, 0.7, 0.5});
  f.vel = {{0, 0.1, 0}, {0, -0.1, 0}, {0, 0.2, 0}, {0, -0.2, 0}};
  d.frames.push_back(f);
  ProfileOptions o;
  o.bins.n = 1;
  o.bins.lo = 0;
  o.bins.hi = 1;
  o.density = 2500;
  const Profiles p = compute_profiles(d, o);
  const double fs = p.species[0].f[0];
  EXPECT_NEAR(p.species[0].sigma_k[0][1], 2500 * fs * 0.01, 1e-15);
  EXPECT_NEAR(p.species[1].sigma_k[0][1], 2500 * fs * 0.04, 1e-15);
  EXPECT_NEAR(p.mix.sigma_k[0][1], 2500 * fs * 0.05, 1e-15);
  EXPECT_NEAR(p.species[1].psi_k[0], 0.8, 1e-12);
  EXPECT_NEAR(p.species[1].R_k[0], 1.6, 1e-12);  // ψ/φ with φ = 1/2
}

// The pair-type split (Fig 6.6a): a small–large, a small–small and a large–large contact, a
// contact with a flat wall and one with a fixed (rough-wall) particle, each with its own force,
// in one bin: each pair's σ^c_yy is its own contact's P l / V, the wall partner collects the wall
// and the fixed-particle contacts, the pairs add up to the mixture's σ^c in every component, and
// the columns appear after all others in the profile table.
TEST(ContactStress, PairTypesSplitTheStressAndAddUpToIt) {
  Dataset d;
  d.species_names = {"s", "l", "rough"};
  Frame f;
  const double rs = 1e-3, rl = 1.5e-3, V = 8e-6;
  add(f, 1, 0, rs, {0.004, 0.004, 0.01});
  add(f, 2, 1, rl, {0.004, 0.004 + rs + rl - 1e-5, 0.01});
  add(f, 3, 0, rs, {0.012, 0.004, 0.01});
  add(f, 4, 0, rs, {0.012, 0.004 + 2 * rs - 1e-5, 0.01});
  add(f, 5, 1, rl, {0.004, 0.014, 0.01});
  add(f, 6, 1, rl, {0.004, 0.014 + 2 * rl - 1e-5, 0.01});
  add(f, 7, 2, rs, {0.016, 0.016, 0.01});
  f.motion[6] = 0;  // prescribed: not counted, a wall partner
  f.has_contacts = true;
  struct Case {
    std::int64_t i, j;
    double P, l;
  };
  const double l_sl = rs + rl - 1e-5, l_ss = 2 * rs - 1e-5, l_ll = 2 * rl - 1e-5;
  const std::vector<Case> cases{{1, 2, 2.0, l_sl}, {3, 4, 3.0, l_ss}, {5, 6, 5.0, l_ll}};
  for (const Case& c : cases) {
    const Vec3 xi = f.pos[static_cast<std::size_t>(c.i - 1)];
    f.contacts.push_back({c.i, c.j, {0.1 * c.P, -c.P, 0.2 * c.P}, {0, c.l, 0}, {xi.x, xi.y + 0.5 * c.l, xi.z}});
  }
  f.contacts.push_back({3, -1, {0, 7.0, 0}, {0, -1e-3, 0}, {0.012, 0.003, 0.01}});       // a wall below s
  f.contacts.push_back({5, 7, {0, 11.0, 0.5}, {0, -1.2e-3, 0}, {0.004, 0.0134, 0.01}});  // the fixed particle
  d.frames.push_back(f);

  const Profiles p = compute_profiles(d, one_bin(StressMethod::point));
  ASSERT_EQ(p.pair_sigma_c.size(), 6u);  // s_s s_l s_wall l_l l_wall wall_wall
  std::vector<std::string> names;
  for (const PairStress& q : p.pair_sigma_c) names.push_back(q.name);
  EXPECT_EQ(names, (std::vector<std::string>{"s_s", "s_l", "s_wall", "l_l", "l_wall", "wall_wall"}));
  EXPECT_NEAR(p.pair_sigma_c[0].sigma_c[0][1], 3.0 * l_ss / V, 1e-9);
  EXPECT_NEAR(p.pair_sigma_c[1].sigma_c[0][1], 2.0 * l_sl / V, 1e-9);
  EXPECT_NEAR(p.pair_sigma_c[2].sigma_c[0][1], 7.0 * 1e-3 / V, 1e-9);
  EXPECT_NEAR(p.pair_sigma_c[3].sigma_c[0][1], 5.0 * l_ll / V, 1e-9);
  EXPECT_NEAR(p.pair_sigma_c[4].sigma_c[0][1], 11.0 * 1.2e-3 / V, 1e-9);
  EXPECT_EQ(p.pair_sigma_c[5].sigma_c[0][1], 0.0);
  for (std::size_t c = 0; c < 6; ++c) {
    double sum = 0.0;
    for (const PairStress& q : p.pair_sigma_c) sum += q.sigma_c[0][c];
    EXPECT_NEAR(sum, p.mix.sigma_c[0][c], 1e-12 * std::fabs(p.mix.sigma_c[0][1])) << "component " << c;
  }
  // The species split [6.24–6.25] is the pair split with unlike pairs halved.
  EXPECT_NEAR(p.species[0].sigma_c[0][1],
              p.pair_sigma_c[0].sigma_c[0][1] + 0.5 * p.pair_sigma_c[1].sigma_c[0][1] + p.pair_sigma_c[2].sigma_c[0][1],
              1e-9);
  const Table t = profile_table(p);
  // The pair columns, then (two species: s and l) the same pairs under the names of Fig 6.6a.
  ASSERT_GE(t.head.size(), 9u);
  EXPECT_EQ(std::vector<std::string>(t.head.end() - 9, t.head.end() - 3),
            (std::vector<std::string>{"sigma_c_yy_s_s", "sigma_c_yy_s_l", "sigma_c_yy_s_wall", "sigma_c_yy_l_l",
                                      "sigma_c_yy_l_wall", "sigma_c_yy_wall_wall"}));
  EXPECT_EQ(std::vector<std::string>(t.head.end() - 3, t.head.end()),
            (std::vector<std::string>{"sigma_c_yy_ss", "sigma_c_yy_sl", "sigma_c_yy_ll"}));
  EXPECT_NEAR(t.rows[0][t.head.size() - 5], 11.0 * 1.2e-3 / V, 1e-9);  // l_wall

  // Counting the fixed particle makes "rough" a species of its own: its contact moves to l_rough.
  ProfileOptions with_fixed = one_bin(StressMethod::point);
  with_fixed.include_fixed = true;
  const Profiles q = compute_profiles(d, with_fixed);
  ASSERT_EQ(q.pair_sigma_c.size(), 10u);
  EXPECT_TRUE(q.size_pair_sigma_c.empty());  // three species: no s and l
  for (const PairStress& ps : q.pair_sigma_c) {
    if (ps.name == "l_rough") {
      EXPECT_NEAR(ps.sigma_c[0][1], 11.0 * 1.2e-3 / V, 1e-9);
    } else if (ps.name == "l_wall") {
      EXPECT_EQ(ps.sigma_c[0][1], 0.0);
    }
  }
}

namespace {

/// Two species named names[0], names[1] of radii r0, r1 in one bin, with a 0–1 contact (P = 2 N),
/// a 0–0 contact (3 N) and a 1–1 contact (5 N), each along y with a tangential part.
Dataset three_contacts(const std::vector<std::string>& names, double r0, double r1) {
  Dataset d;
  d.species_names = names;
  Frame f;
  add(f, 1, 0, r0, {0.004, 0.004, 0.01});
  add(f, 2, 1, r1, {0.004, 0.004 + r0 + r1 - 1e-5, 0.01});
  add(f, 3, 0, r0, {0.012, 0.004, 0.01});
  add(f, 4, 0, r0, {0.012, 0.004 + 2 * r0 - 1e-5, 0.01});
  add(f, 5, 1, r1, {0.004, 0.014, 0.01});
  add(f, 6, 1, r1, {0.004, 0.014 + 2 * r1 - 1e-5, 0.01});
  f.has_contacts = true;
  const std::vector<std::array<std::int64_t, 2>> pairs{{1, 2}, {3, 4}, {5, 6}};
  const double P[3] = {2.0, 3.0, 5.0};
  for (std::size_t c = 0; c < 3; ++c) {
    const Vec3 xi = f.pos[static_cast<std::size_t>(pairs[c][0] - 1)],
               xj = f.pos[static_cast<std::size_t>(pairs[c][1] - 1)];
    const Vec3 l{0, xj.y - xi.y, 0};
    f.contacts.push_back(
        {pairs[c][0], pairs[c][1], {0.1 * P[c], -P[c], 0.2 * P[c]}, l, {xi.x, xi.y + 0.5 * l.y, xi.z}});
  }
  d.frames.push_back(f);
  return d;
}

double column(const Table& t, const std::string& name) {
  const auto it = std::find(t.head.begin(), t.head.end(), name);
  if (it == t.head.end()) {
    ADD_FAILURE() << "no column " << name;
    return std::nan("");
  }
  return t.rows.at(0).at(static_cast<std::size_t>(it - t.head.begin()));
}

}  // namespace

// Fig 6.6a's σ^{c,ss}, σ^{c,sl}, σ^{c,ll} of a two-species mixture: s is the species of smaller
// mean diameter, whichever is listed first; the columns equal the named pairs' and come after
// every other column; equal radii leave them out.
TEST(ContactStress, SmallLargePairColumnsFollowTheDiameters) {
  const double V = 8e-6;
  for (const bool large_first : {false, true}) {
    const std::vector<std::string> names =
        large_first ? std::vector<std::string>{"big", "tiny"} : std::vector<std::string>{"tiny", "big"};
    const double r0 = large_first ? 1.5e-3 : 1e-3, r1 = large_first ? 1e-3 : 1.5e-3;
    const Profiles p = compute_profiles(three_contacts(names, r0, r1), one_bin(StressMethod::point));
    const Table t = profile_table(p);
    // Only appended: the header without the last three columns is the table without them.
    Profiles without = p;
    without.size_pair_sigma_c.clear();
    const Table t0 = profile_table(without);
    ASSERT_EQ(t.head.size(), t0.head.size() + 3) << large_first;
    EXPECT_EQ(std::vector<std::string>(t.head.begin(), t.head.end() - 3), t0.head);
    EXPECT_EQ(std::vector<std::string>(t.head.end() - 3, t.head.end()),
              (std::vector<std::string>{"sigma_c_yy_ss", "sigma_c_yy_sl", "sigma_c_yy_ll"}));
    EXPECT_EQ(column(t, "sigma_c_yy_ss"), column(t, "sigma_c_yy_tiny_tiny"));
    EXPECT_EQ(column(t, "sigma_c_yy_ll"), column(t, "sigma_c_yy_big_big"));
    EXPECT_EQ(column(t, "sigma_c_yy_sl"), column(t, large_first ? "sigma_c_yy_big_tiny" : "sigma_c_yy_tiny_big"));
    // The values themselves, P l / V: the 0–0 contact (3 N) is the small–small one when the small
    // species is listed first, else the large–large one; the 1–1 contact (5 N) the other.
    const double P_ss = large_first ? 5.0 : 3.0, P_ll = large_first ? 3.0 : 5.0;
    EXPECT_NEAR(column(t, "sigma_c_yy_ss"), P_ss * (2e-3 - 1e-5) / V, 1e-9) << large_first;
    EXPECT_NEAR(column(t, "sigma_c_yy_sl"), 2.0 * (2.5e-3 - 1e-5) / V, 1e-9) << large_first;
    EXPECT_NEAR(column(t, "sigma_c_yy_ll"), P_ll * (3e-3 - 1e-5) / V, 1e-9) << large_first;
  }
  // Equal radii: which is s cannot be decided, so no alias columns.
  const Profiles e = compute_profiles(three_contacts({"a", "b"}, 1e-3, 1e-3), one_bin(StressMethod::point));
  EXPECT_FALSE(e.pair_sigma_c.empty());
  EXPECT_TRUE(e.size_pair_sigma_c.empty());
  // A species named like an alias would give two columns of one name: no aliases either.
  const Profiles n = compute_profiles(three_contacts({"ss", "ll"}, 1e-3, 1.5e-3), one_bin(StressMethod::point));
  EXPECT_TRUE(n.size_pair_sigma_c.empty());
}
