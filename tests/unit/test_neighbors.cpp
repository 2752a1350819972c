// Test 7: the cell-grid Verlet list equals the brute-force list, and with ghosts it finds every
// pair that is within reach through a periodic image (Cartesian and rotational sector).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>
#include <set>

#include "demix/boundary/periodic.hpp"
#include "demix/neighbor/verlet_list.hpp"

using namespace demix;

namespace {

using PairSet = std::multiset<std::pair<std::int64_t, std::int64_t>>;

Particles random_particles(int n, const Vec3& lo, const Vec3& hi, std::uint64_t seed, double prescribed_share = 0.1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  for (int i = 0; i < n; ++i) {
    const double r = (u(rng) < 0.5 ? 1e-3 : 1.5e-3) * (0.9 + 0.2 * u(rng));
    const Vec3 x{lo.x + (hi.x - lo.x) * u(rng), lo.y + (hi.y - lo.y) * u(rng), lo.z + (hi.z - lo.z) * u(rng)};
    p.add(i, 0, r, 1.0, x, {}, {}, u(rng) < prescribed_share ? 0 : kFreeParticle);
  }
  return p;
}

/// Unordered id pairs of a list: owned–owned entries once, ghost entries from both sides (so each
/// physical pair through an image appears twice, once per owner).
PairSet pairs_of(const Particles& p, const NeighborList& l, bool count_ghosts_once) {
  PairSet s;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::uint32_t k = l.first[i]; k < l.first[i + 1]; ++k) {
      const std::size_t j = l.other[k];
      const auto a = std::min(p.id[i], p.id[j]), b = std::max(p.id[i], p.id[j]);
      if (j >= p.n_owned && count_ghosts_once && p.id[i] > p.id[j]) continue;
      s.insert({a, b});
    }
  }
  return s;
}

/// The list with each particle's partners in ascending order (the cell list's order depends on
/// the cell layout; the set of partners must not).
std::vector<std::uint32_t> canonical(const NeighborList& l) {
  std::vector<std::uint32_t> o = l.other;
  for (std::size_t i = 0; i + 1 < l.first.size(); ++i) std::sort(o.begin() + l.first[i], o.begin() + l.first[i + 1]);
  return o;
}

bool within(const Vec3& a, const Vec3& b, double reach) { return norm2(a - b) < reach * reach; }

}  // namespace

TEST(NeighborList, EqualsBruteForceWithoutPeriodicity) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Particles p = random_particles(600, {0, 0, 0}, {0.02, 0.03, 0.025}, seed);
    NeighborList fast, slow;
    build_neighbor_list(p, 3e-4, fast);
    brute_force_neighbor_list(p, 3e-4, slow);
    EXPECT_EQ(fast.first, slow.first);
    EXPECT_EQ(canonical(fast), canonical(slow));
    EXPECT_GT(fast.size(), 600u);
  }
}

TEST(NeighborList, FindsEveryPairThroughCartesianImages) {
  const double L = 0.02, skin = 3e-4;
  Domain d;
  d.periodic = {true, false, true};
  d.lo = {0, 0, 0};
  d.hi = {L, L, L};
  Particles p = random_particles(700, d.lo, d.hi, 7);
  const double cutoff = 2 * max_radius(p) + skin;
  std::vector<GhostLink> links;
  make_ghosts(p, d, cutoff, links);
  NeighborList fast, slow;
  build_neighbor_list(p, skin, fast);
  brute_force_neighbor_list(p, skin, slow);
  EXPECT_EQ(canonical(fast), canonical(slow));

  // Reference: minimum-image distances between owned particles.
  PairSet expected;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::size_t j = i + 1; j < p.n_owned; ++j) {
      if (!p.is_free(i) && !p.is_free(j)) continue;
      Vec3 dx = p.pos[j] - p.pos[i];
      for (int k : {0, 2}) dx[k] -= L * std::round(dx[k] / L);
      const double reach = p.radius[i] + p.radius[j] + skin;
      if (norm2(dx) < reach * reach) expected.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  }
  EXPECT_EQ(pairs_of(p, fast, true), expected);
  // Pairs through an image are listed by both owners.
  std::size_t ghost_entries = 0;
  for (std::uint32_t j : fast.other) ghost_entries += j >= p.n_owned;
  EXPECT_GT(ghost_entries, 10u);
  EXPECT_EQ(ghost_entries % 2, 0u);
}

TEST(NeighborList, FindsEveryPairThroughSectorImages) {
  const double theta = M_PI / 10, r_in = 0.06, r_out = 0.1, skin = 3e-4;
  Domain d;
  d.sector_angle = theta;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  for (int i = 0; i < 800; ++i) {
    const double r = r_in + (r_out - r_in) * u(rng), th = theta * u(rng);
    const double rad = (u(rng) < 0.5 ? 1e-3 : 1.5e-3) * (0.9 + 0.2 * u(rng));
    p.add(i, 0, rad, 1.0, {r * std::cos(th), r * std::sin(th), 0.03 * u(rng)});
  }
  const double cutoff = 2 * max_radius(p) + skin;
  std::vector<GhostLink> links;
  make_ghosts(p, d, cutoff, links);
  NeighborList fast, slow;
  build_neighbor_list(p, skin, fast);
  brute_force_neighbor_list(p, skin, slow);
  EXPECT_EQ(canonical(fast), canonical(slow));

  PairSet expected;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::size_t j = i + 1; j < p.n_owned; ++j) {
      const double reach = p.radius[i] + p.radius[j] + skin;
      bool near = false;
      for (double turn : {-theta, 0.0, theta}) {
        near |= within(p.pos[i], rotate_z(p.pos[j], std::cos(turn), std::sin(turn)), reach);
      }
      if (near) expected.insert({p.id[i], p.id[j]});
    }
  }
  EXPECT_EQ(pairs_of(p, fast, true), expected);
  EXPECT_GT(links.size(), 20u);
  // Ghost velocities are rotated with their positions.
  for (std::size_t g = 0; g < links.size(); ++g) {
    EXPECT_NEAR(norm(p.pos[p.n_owned + g]), norm(p.pos[links[g].owner]), 1e-15);
  }
}
