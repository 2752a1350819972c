// The contact history alone (engine/contact_history.hpp): the tangential spring δ_t of a pair
// [3.12] survives a list rebuild whatever happens to the pair's listing — the particles are
// reordered, the half list holds the pair from the other side, the pair goes from direct to
// through a sector face (a ghost rotated by R) and back — with ξ_ij from i's view and
// ξ_ji = −R ξ_ij; a pair that no longer overlaps, or whose spring was stale, starts from zero.
#include <gtest/gtest.h>

#include <cmath>

#include "demix/core/error.hpp"
#include "demix/engine/contact_history.hpp"

namespace demix {
namespace {

using detail::ContactHistory;

constexpr double kR = 1e-3;

/// Particles with the given ids at x = 1.9 R × k (neighbours overlap, next-but-one do not).
Particles row(const std::vector<std::int64_t>& ids, const std::vector<double>& xs) {
  Particles P;
  for (std::size_t k = 0; k < ids.size(); ++k) P.add(ids[k], 0, kR, 1.0, {xs[k], 0, 0});
  return P;
}

/// A half list from (i, j) pairs of local indices (entries of i in the given order).
NeighborList list_of(std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  NeighborList L;
  L.first.assign(n + 1, 0);
  for (const auto& [i, j] : pairs) ++L.first[i + 1];
  for (std::size_t i = 0; i < n; ++i) L.first[i + 1] += L.first[i];
  L.other.resize(pairs.size());
  std::vector<std::uint32_t> fill(L.first.begin(), L.first.end() - 1);
  for (const auto& [i, j] : pairs) L.other[fill[i]++] = j;
  return L;
}

/// Entry of (i, j) in L, or -1.
long entry(const NeighborList& L, std::size_t i, std::size_t j) {
  for (std::uint32_t k = L.first[i]; k < L.first[i + 1]; ++k) {
    if (L.other[k] == j) return k;
  }
  return -1;
}

void expect_vec(const Vec3& got, const Vec3& want, const char* what) {
  EXPECT_EQ(got.x, want.x) << what;
  EXPECT_EQ(got.y, want.y) << what;
  EXPECT_EQ(got.z, want.z) << what;
}

/// A first build of L over P (all springs zero), then the given springs on entries (i, j).
ContactHistory loaded(const NeighborList& L, const Particles& P,
                      const std::vector<std::tuple<std::size_t, std::size_t, Vec3>>& springs) {
  ContactHistory h;
  h.hand_over(L, P, {}, nullptr, false, 1);
  for (const auto& [i, j, s] : springs) {
    const long k = entry(L, i, j);
    EXPECT_GE(k, 0);
    h.springs()[k] = s;
    h.touched()[k] = 1;
  }
  return h;
}

TEST(HistoryHandOver, SpringsFollowTheIdsThroughAReorderAndASwappedHalfList) {
  // Ids 10, 11, 12 in a row; pairs (10, 11) and (11, 12) touch, (10, 12) is listed but apart.
  const Particles P = row({10, 11, 12}, {0.0, 1.9 * kR, 3.8 * kR});
  const NeighborList L = list_of(3, {{0, 1}, {0, 2}, {1, 2}});
  const Vec3 s01{1e-6, 2e-6, 0}, s12{0, -3e-6, 4e-6};
  ContactHistory h = loaded(L, P, {{0, 1, s01}, {1, 2, s12}});
  h.keep_loaded(L, P.id.data(), 3, 1);

  // Reversed order: local 0 = id 12, 1 = id 11, 2 = id 10; old index of new k is 2 − k. The half
  // list now holds both pairs from the other side.
  const Particles Q = row({12, 11, 10}, {3.8 * kR, 1.9 * kR, 0.0});
  const NeighborList M = list_of(3, {{0, 1}, {0, 2}, {1, 2}});
  const std::vector<std::uint32_t> old_index{2, 1, 0};
  h.hand_over(M, Q, {}, old_index.data(), true, 2);
  expect_vec(h.spring(entry(M, 0, 1)), -1.0 * s12, "(12, 11) = −ξ(11, 12)");
  expect_vec(h.spring(entry(M, 1, 2)), -1.0 * s01, "(11, 10) = −ξ(10, 11)");
  expect_vec(h.spring(entry(M, 0, 2)), {}, "(12, 10) never touched");
  EXPECT_EQ(h.touched()[entry(M, 0, 2)], 0);
  EXPECT_EQ(h.touched()[entry(M, 0, 1)], 1);

  // Kept from the same side: the spring itself.
  ContactHistory same = loaded(L, P, {{0, 1, s01}, {1, 2, s12}});
  same.keep_loaded(L, P.id.data(), 3, 1);
  const std::vector<std::uint32_t> identity{0, 1, 2};
  same.hand_over(L, P, {}, identity.data(), true, 1);
  expect_vec(same.spring(entry(L, 0, 1)), s01, "(10, 11) kept");
  expect_vec(same.spring(entry(L, 1, 2)), s12, "(11, 12) kept");
}

TEST(HistoryHandOver, StaleAndSeparatedSpringsStartFromZero) {
  const Particles P = row({0, 1}, {0.0, 1.9 * kR});
  const NeighborList L = list_of(2, {{0, 1}});
  ContactHistory h = loaded(L, P, {{0, 1, {1e-6, 0, 0}}});
  h.touched()[0] = 0;  // the pair separated at the last evaluation: its spring is stale
  expect_vec(h.spring(0), {}, "a stale spring reads as zero");
  h.keep_loaded(L, P.id.data(), 2, 1);
  const std::vector<std::uint32_t> identity{0, 1};
  h.hand_over(L, P, {}, identity.data(), true, 1);
  expect_vec(h.spring(0), {}, "stale: not handed over");

  ContactHistory g = loaded(L, P, {{0, 1, {1e-6, 0, 0}}});
  g.keep_loaded(L, P.id.data(), 2, 1);
  const Particles apart = row({0, 1}, {0.0, 2.5 * kR});  // listed (within the skin) but apart
  g.hand_over(L, apart, {}, identity.data(), true, 1);
  expect_vec(g.spring(0), {}, "apart now: zero");
  EXPECT_EQ(g.touched()[0], 0);
}

/// Two particles near the faces of a sector of angle Θ about z: a (id 1) just above θ = 0, b
/// (id 2) just below θ = Θ, so that b's image rotated by −Θ touches a.
struct SectorPair {
  static constexpr double kTheta = 0.1, kRadius = 0.1;
  Vec3 a{kRadius, 0.95 * kR, 0};
  Vec3 b_image{kRadius, -0.95 * kR, 0};                           // b seen from a's side of the face
  ImageTransform to_a{std::cos(-kTheta), std::sin(-kTheta), {}};  // b → its image next to a
  ImageTransform to_b{std::cos(kTheta), std::sin(kTheta), {}};    // a → its image next to b
  Vec3 b() const { return to_b.point(b_image); }
};

TEST(HistoryHandOver, DirectPairThroughTheSectorFaceGetsTheReverseSpringRotated) {
  // Before: a and b are both owned on the same side (b not yet wrapped), listed directly with the
  // pair held by b: ξ_ba in b's frame, which is a's frame too (no face between them).
  const SectorPair s;
  Particles P;
  P.add(2, 0, kR, 1.0, s.b_image);
  P.add(1, 0, kR, 1.0, s.a);
  const NeighborList L = list_of(2, {{0, 1}});
  const Vec3 xi_ba{0, 2e-6, 3e-6};
  ContactHistory h = loaded(L, P, {{0, 1, xi_ba}});

  // The rebuild: b wraps through the face by R = rot(+Θ) and rotates its own springs with it
  // (ξ_ba → R ξ_ba), the loaded springs are kept, the particles reordered a first; each owner
  // lists the pair through the other's ghost.
  h.rotate(L.first[0], L.first[1], s.to_b);
  h.keep_loaded(L, P.id.data(), 2, 1);
  Particles Q;
  Q.add(1, 0, kR, 1.0, s.a);
  Q.add(2, 0, kR, 1.0, s.b());
  Q.add_ghost(1, s.to_a.point(Q.pos[1]), {}, {});  // ghost 2: b seen next to a
  Q.add_ghost(0, s.to_b.point(Q.pos[0]), {}, {});  // ghost 3: a seen next to b
  const std::vector<GhostLink> ghosts{{1, s.to_a}, {0, s.to_b}};
  const NeighborList M = list_of(2, {{0, 2}, {1, 3}});
  const std::vector<std::uint32_t> old_index{1, 0};  // new a was old 1, new b old 0
  h.hand_over(M, Q, ghosts, old_index.data(), true, 1);
  // b's own entry keeps its (rotated) spring; a's entry is −R⁻¹ of it: −ξ_ba in a's frame.
  const Vec3 rotated = s.to_b.vector(xi_ba);
  expect_vec(h.spring(entry(M, 1, 3)), rotated, "b's entry: its own spring, in its frame");
  const Vec3 want = -1.0 * s.to_a.vector(rotated);
  const Vec3 got = h.spring(entry(M, 0, 2));
  EXPECT_NEAR(got.x, want.x, 1e-20);
  EXPECT_NEAR(got.y, want.y, 1e-20);
  EXPECT_NEAR(got.z, want.z, 1e-20);
  // Physically: a's spring is minus b's, in a's frame (ξ_ab = −ξ_ba), to round-off of R R⁻¹.
  EXPECT_NEAR(got.y, -xi_ba.y, 1e-18);
  EXPECT_NEAR(got.z, -xi_ba.z, 1e-18);
}

TEST(HistoryHandOver, ExportImportRoundTripsAndRefusesAnotherList) {
  const Particles P = row({5, 6, 7}, {0.0, 1.9 * kR, 3.8 * kR});
  const NeighborList L = list_of(3, {{0, 1}, {1, 2}});
  ContactHistory h = loaded(L, P, {{0, 1, {1e-6, 0, 0}}, {1, 2, {0, 0, 2e-6}}});
  h.touched()[1] = 0;  // stale: exported as zero
  std::vector<std::uint64_t> keys;
  std::vector<Vec3> springs;
  h.export_to(L, P, keys, springs);
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0], (std::uint64_t{5} << 32) | 6u);
  expect_vec(springs[1], {}, "stale exported as zero");
  ContactHistory r;
  r.import_from(L, P, keys, springs);
  expect_vec(r.spring(0), {1e-6, 0, 0}, "imported");
  EXPECT_EQ(r.touched()[1], 1);
  const NeighborList other = list_of(3, {{0, 2}, {1, 2}});
  EXPECT_THROW(r.import_from(other, P, keys, springs), InputError);
}

}  // namespace
}  // namespace demix
