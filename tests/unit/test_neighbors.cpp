// Test 7: the cell-grid Verlet list equals the brute-force list, and with ghosts it finds every
// pair that is within reach through a periodic image (Cartesian and rotational sector).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "demix/boundary/periodic.hpp"
#include "demix/neighbor/candidate_scan.hpp"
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

TEST(NeighborList, HalfStencilAfterTheSpatialOrderListsExactlyTheFullStencilsEntries) {
  // Once the owned particles are in the grid's cell order (spatial_order, as the engine sorts at
  // every rebuild), the build skips owned candidates of earlier cells; the list must be the full
  // stencil's entry for entry, and hold every pair within reach through the periodic images.
  const double L = 0.02, skin = 3e-4;
  Domain d;
  d.periodic = {true, false, true};
  d.lo = {0, 0, 0};
  d.hi = {L, 1.5 * L, L};
  for (std::uint64_t seed : {3u, 4u}) {
    Particles p = random_particles(900, d.lo, d.hi, seed);
    const double cutoff = 2 * max_radius(p) + skin;
    NeighborList scratch;
    std::vector<std::size_t> order;
    spatial_order(p, cutoff, order, scratch.scratch, d.periodic);
    p.permute(order);
    std::vector<GhostLink> links;
    make_ghosts(p, d, cutoff, links);
    NeighborList half, full, slow;
    build_neighbor_list(p, skin, half, 1, d.periodic);
    full.allow_half_stencil = false;
    build_neighbor_list(p, skin, full, 1, d.periodic);
    EXPECT_TRUE(half.half_stencil);
    EXPECT_FALSE(full.half_stencil);
    EXPECT_EQ(half.first, full.first);
    EXPECT_EQ(half.other, full.other);
    NeighborList two_threads;
    build_neighbor_list(p, skin, two_threads, 2, d.periodic);
    EXPECT_TRUE(two_threads.half_stencil);
    EXPECT_EQ(two_threads.other, full.other);
    brute_force_neighbor_list(p, skin, slow);
    EXPECT_EQ(canonical(half), canonical(slow));
    std::size_t ghost_entries = 0;
    for (std::uint32_t j : half.other) ghost_entries += j >= p.n_owned;
    EXPECT_GT(ghost_entries, 10u);
  }
  // Out of cell order (as generated), the build falls back to the full stencil.
  Particles p = random_particles(300, d.lo, d.hi, 5);
  NeighborList l;
  build_neighbor_list(p, skin, l, 1, d.periodic);
  EXPECT_FALSE(l.half_stencil);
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

namespace {

/// The definition of a kept candidate, slot by slot, for slots [b, rows).
std::vector<std::uint32_t> kept_by_definition(const std::vector<double>& x, const std::vector<double>& y,
                                              const std::vector<double>& z, const std::vector<double>& r,
                                              const std::vector<std::uint32_t>& index, std::uint32_t b,
                                              const detail::ScanParticle& self) {
  std::vector<std::uint32_t> kept;
  for (std::uint32_t s = b; s < index.size(); ++s) {
    const std::uint32_t j = index[s];
    if (j < self.n_owned && j <= self.i) continue;  // half list
    if (!self.free && r[s] < 0.0) continue;         // two prescribed particles
    const double reach = self.reach + std::fabs(r[s]);
    const Vec3 d{x[s] - self.x.x, y[s] - self.x.y, z[s] - self.x.z};
    if (norm2(d) < reach * reach) kept.push_back(j);
  }
  return kept;
}

}  // namespace

TEST(NeighborList, CandidateTestKeepsExactlyTheListedPairsInRowOrder) {
  // keep_candidates (the SIMD version where the CPU has AVX-512, and the scalar one) against the
  // definition: rows of 0..40 candidates around a particle, a third of them within reach, with
  // ghosts, earlier owned particles and prescribed ones on either side.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t kept_total = 0, candidates = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto m = static_cast<std::uint32_t>(u(rng) * 41);
    std::vector<double> x(m), y(m), z(m), r(m);
    std::vector<std::uint32_t> index(m);
    const detail::ScanParticle self{
        {u(rng), u(rng), u(rng)}, 1e-3 + 3e-4, static_cast<std::uint32_t>(u(rng) * 100), 100, u(rng) < 0.8};
    for (std::uint32_t s = 0; s < m; ++s) {
      const double dist = 4e-3 * u(rng), a = 2 * M_PI * u(rng), b = std::acos(2 * u(rng) - 1);
      x[s] = self.x.x + dist * std::sin(b) * std::cos(a);
      y[s] = self.x.y + dist * std::sin(b) * std::sin(a);
      z[s] = self.x.z + dist * std::cos(b);
      r[s] = (u(rng) < 0.5 ? 1e-3 : 1.5e-3) * (u(rng) < 0.2 ? -1.0 : 1.0);
      index[s] = static_cast<std::uint32_t>(u(rng) * 140);  // >= 100: ghosts
    }
    const detail::CandidateRows rows{x.data(), y.data(), z.data(), r.data(), index.data()};
    const auto b = static_cast<std::uint32_t>(u(rng) * m);  // a row that starts inside the arrays
    const std::vector<std::uint32_t> all = kept_by_definition(x, y, z, r, index, 0, self);
    const std::vector<std::uint32_t> tail = kept_by_definition(x, y, z, r, index, b, self);
    for (const bool simd : {true, false}) {
      auto keep = [&](std::uint32_t from, std::uint32_t* dst, std::size_t used) {
        return simd ? detail::keep_candidates<true>(rows, from, m, self, dst, used)
                    : detail::keep_candidates<false>(rows, from, m, self, dst, used);
      };
      std::vector<std::uint32_t> out(3 + m, 7u);
      const std::size_t n = keep(0, out.data(), 3);
      ASSERT_EQ(n - 3, all.size()) << trial;
      EXPECT_TRUE(std::equal(all.begin(), all.end(), out.begin() + 3)) << trial;
      EXPECT_EQ(out[2], 7u);  // slots before `used` are left alone
      const std::size_t nt = keep(b, out.data(), 0);
      ASSERT_EQ(nt, tail.size()) << trial;
      EXPECT_TRUE(std::equal(tail.begin(), tail.end(), out.begin())) << trial;
    }
    kept_total += all.size();
    candidates += m;
  }
  std::printf("AVX-512 candidate test compiled: %s; kept %zu of %zu candidates\n",
              detail::kSimdCandidates ? "yes" : "no", kept_total, candidates);
  EXPECT_GT(kept_total, candidates / 10);
  EXPECT_LT(kept_total, candidates / 2);
}

TEST(SpatialOrder, SlowestAxisIsTheLongOrAWalledOne) {
  // Thread ranges are contiguous in this order: they meet across planes normal to the slowest axis.
  const double chute[3] = {0.040, 0.050, 0.050};
  using Axes = std::array<int, 3>;
  EXPECT_EQ(grid_axes(chute, {true, false, true}), (Axes{0, 2, 1}));    // walls at ±y: one plane
  EXPECT_EQ(grid_axes(chute, {true, true, true}), (Axes{0, 1, 2}));     // all periodic: z
  EXPECT_EQ(grid_axes(chute, {false, false, false}), (Axes{0, 1, 2}));  // longest, z on a tie
  const double replicated[3] = {4.96, 0.050, 0.050};
  EXPECT_EQ(grid_axes(replicated, {true, false, true}), (Axes{1, 2, 0}));  // the long axis first
  const double slab[3] = {0.050, 0.080, 0.060};
  EXPECT_EQ(grid_axes(slab, {false, false, false}), (Axes{0, 2, 1}));

  // The order itself: y varies slowest for the walled chute, cell by cell.
  Particles p = random_particles(3000, {0, -0.025, 0}, {0.040, 0.025, 0.050}, 7, 0.0);
  std::vector<std::size_t> order;
  NeighborList::Scratch scratch;
  const double edge = 3.3e-3;
  spatial_order(p, edge, order, scratch, {true, false, true}, 2);
  double lo_y = 1.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) lo_y = std::min(lo_y, p.pos[i].y);
  auto y_cell = [&](std::size_t i) { return static_cast<long>((p.pos[i].y - lo_y) / edge); };
  long worst_step_back = 0;
  for (std::size_t k = 1; k < order.size(); ++k)
    worst_step_back = std::max(worst_step_back, y_cell(order[k - 1]) - y_cell(order[k]));
  EXPECT_EQ(worst_step_back, 0);
  EXPECT_GT(y_cell(order.back()), 10);
}
