// The batched pair kernel (engine/pair_batch.hpp) computes every contact with exactly the
// operations of the scalar reference: rotate_spring_into_plane, + dt v_t, evaluate_contact
// [3.10, 3.12, 3.14, 3.15]. Random contacts — sticking and sliding, new contacts (zero spring),
// springs normal to the contact, zero tangential stiffness, attractive damping with and without
// the clamp — must give the same bits.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>

#include "demix/contact/laws.hpp"
#include "demix/engine/pair_batch.hpp"

namespace demix {
namespace {

struct Case {
  Vec3 d, vi, vj, wi, wj, spring;
  double ri, rj;
  PairParams p;
};

Case random_case(std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), r(0.8e-3, 1.7e-3);
  Case c;
  c.ri = r(g);
  c.rj = r(g);
  const Vec3 dir{u(g), u(g), u(g)};
  const double overlap = 1e-6 * (1.0 + 50.0 * (u(g) + 1.0));
  c.d = (c.ri + c.rj - overlap) / norm(dir) * dir;
  const double v = 0.5 * (u(g) + 1.0);
  c.vi = v * Vec3{u(g), u(g), u(g)};
  c.vj = v * Vec3{u(g), u(g), u(g)};
  c.wi = 300.0 * Vec3{u(g), u(g), u(g)};
  c.wj = 300.0 * Vec3{u(g), u(g), u(g)};
  const int kind = static_cast<int>(g() % 4);
  if (kind == 0) {
    c.spring = {};  // a new contact
  } else if (kind == 1) {
    c.spring = 1e-6 * (c.d / norm(c.d));  // along the normal: rotates to zero
  } else {
    c.spring = 1e-5 * (u(g) + 1.0) * Vec3{u(g), u(g), u(g)};
  }
  c.p = {2e8 * (u(g) + 1.5), 1e8 * (u(g) + 1.5), 30.0 * (u(g) + 1.5), 20.0 * (u(g) + 1.5), 0.5 * (u(g) + 1.0)};
  if (g() % 8 == 0) c.p.kt = 0.0;
  return c;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

template <class Law, bool kAdvance>
void check_many(bool clamp, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  const double dt = kAdvance ? 1e-5 : 0.0;
  int sliding = 0, sticking = 0, checked = 0;
  for (int round = 0; round < 200; ++round) {
    detail::PairBatch b;
    Case cs[detail::PairBatch::kSize];
    b.count = 1 + static_cast<int>(g() % detail::PairBatch::kSize);
    for (int c = 0; c < b.count; ++c) {
      const Case& x = cs[c] = random_case(g);
      b.dx[c] = x.d.x, b.dy[c] = x.d.y, b.dz[c] = x.d.z;
      b.ri[c] = x.ri, b.rj[c] = x.rj;
      b.vix[c] = x.vi.x, b.viy[c] = x.vi.y, b.viz[c] = x.vi.z;
      b.vjx[c] = x.vj.x, b.vjy[c] = x.vj.y, b.vjz[c] = x.vj.z;
      b.wix[c] = x.wi.x, b.wiy[c] = x.wi.y, b.wiz[c] = x.wi.z;
      b.wjx[c] = x.wj.x, b.wjy[c] = x.wj.y, b.wjz[c] = x.wj.z;
      b.sx[c] = x.spring.x, b.sy[c] = x.spring.y, b.sz[c] = x.spring.z;
      b.kn[c] = x.p.kn, b.kt[c] = x.p.kt, b.eta_n[c] = x.p.eta_n, b.eta_t[c] = x.p.eta_t, b.mu[c] = x.p.mu;
    }
    detail::evaluate_batch<Law, kAdvance>(b, dt, clamp);
    for (int c = 0; c < b.count; ++c) {
      const Case& x = cs[c];
      // The single-pass reference (the engine's loop before batching).
      const double dist = std::sqrt(norm2(x.d));
      const Vec3 n = x.d * (1.0 / dist);
      const Vec3 vrel = (x.vj - cross(x.wj, x.rj * n)) - (x.vi + cross(x.wi, x.ri * n));
      const Vec3 vt = tangential_part(vrel, n);
      Vec3 xi = rotate_spring_into_plane(x.spring, n);
      if (kAdvance) xi = xi + dt * vt;
      const ContactForce f = evaluate_contact<Law>(x.p, (x.ri + x.rj) - dist, n, vrel, xi, clamp);
      const Vec3 ti = cross(x.ri * n, f.tangential), tj = cross(x.rj * n, f.tangential);
      const double got[15] = {b.fx[c],  b.fy[c],  b.fz[c],  b.tix[c], b.tiy[c], b.tiz[c], b.tjx[c], b.tjy[c],
                              b.tjz[c], b.nsx[c], b.nsy[c], b.nsz[c], b.vtx[c], b.vty[c], b.vtz[c]};
      const double want[15] = {f.force.x, f.force.y,  f.force.z,  ti.x,       ti.y, ti.z, tj.x, tj.y,
                               tj.z,      f.spring.x, f.spring.y, f.spring.z, vt.x, vt.y, vt.z};
      for (int q = 0; q < 15; ++q) {
        ASSERT_TRUE(same_bits(got[q], want[q]))
            << "contact " << c << " of round " << round << ", output " << q << ": " << got[q] << " vs " << want[q];
      }
      ++(f.sliding ? sliding : sticking);
      ++checked;
    }
  }
  // Both branches of the Coulomb cap were exercised.
  EXPECT_GT(sliding, checked / 20);
  EXPECT_GT(sticking, checked / 20);
}

TEST(PairBatch, HertzMindlinVerletEqualsScalarReferenceBitForBit) { check_many<HertzMindlinTsuji, true>(false, 1); }
TEST(PairBatch, HertzMindlinClampedEqualsScalarReference) { check_many<HertzMindlinTsuji, true>(true, 2); }
TEST(PairBatch, RungeKuttaStageEqualsScalarReference) { check_many<HertzMindlinTsuji, false>(false, 3); }
TEST(PairBatch, LinearSpringDashpotEqualsScalarReference) { check_many<LinearSpringDashpot, true>(true, 4); }

}  // namespace
}  // namespace demix
