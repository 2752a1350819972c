#pragma once
// Batched evaluation of particle–particle contacts (internal to the engine's force loop).
//
// The pair loop runs in three passes over batches of touching pairs instead of one branchy pass
// over list entries:
//   1. scan    — for each list entry, is the pair touching (|x_j − x_i| < R_i + R_j)? The index
//                of a touching entry is appended without a branch, and the entry is flagged
//                (velocity Verlet: a separated pair's spring is then stale, not reset).
//   2. gather  — the state of each touching pair is copied into the structure-of-arrays batch;
//   3. evaluate — one loop without branches over the batch computes the contact geometry, the
//                relative velocity [3.10], the rotated spring [3.12] and the Hertz–Mindlin force
//                with Tsuji damping and the Coulomb cap [3.14, 3.15] for every pair; the compiler
//                vectorises it (sqrt and division are correctly rounded in SIMD as in scalar);
//   4. scatter — forces, torques and springs go back in list order.
// In the chute about 30 % of the list entries touch, at random: the single-pass loop paid a
// mispredicted branch per entry and a serial dependency chain (three square roots, two
// divisions) per contact. The law itself is contact_law() and the spring's rotation
// rotate_into_tangent_plane() (contact/laws.hpp), the functions the wall loop calls: a pair and a
// wall contact run the same operations, and the result is bit for bit that of a single pass.
#include <bit>
#include <cmath>
#include <cstdint>

#include "demix/contact/laws.hpp"
#include "demix/core/vec3.hpp"

namespace demix::detail {

/// Touching pairs of one batch, structure of arrays (inputs, then outputs of evaluate_batch).
struct PairBatch {
  static constexpr int kSize = 64;
  int count = 0;
  std::uint32_t i[kSize], j[kSize], k[kSize];  // particles and list entry
  std::uint32_t held[kSize];                   // 1: the stored spring holds, 0: start from zero
  // inputs
  alignas(64) double dx[kSize], dy[kSize], dz[kSize];  // x_j − x_i
  alignas(64) double ri[kSize], rj[kSize];
  alignas(64) double vix[kSize], viy[kSize], viz[kSize];
  alignas(64) double vjx[kSize], vjy[kSize], vjz[kSize];
  alignas(64) double wix[kSize], wiy[kSize], wiz[kSize];
  alignas(64) double wjx[kSize], wjy[kSize], wjz[kSize];
  alignas(64) double sx[kSize], sy[kSize], sz[kSize];  // spring before rotation
  alignas(64) double kn[kSize], kt[kSize], eta_n[kSize], eta_t[kSize], mu[kSize];
  // outputs
  alignas(64) double fx[kSize], fy[kSize], fz[kSize];     // total force on i
  alignas(64) double tix[kSize], tiy[kSize], tiz[kSize];  // torque on i: (R_i n) × F_t
  alignas(64) double tjx[kSize], tjy[kSize], tjz[kSize];  // torque on j: (R_j n) × F_t
  alignas(64) double nsx[kSize], nsy[kSize], nsz[kSize];  // spring after the Coulomb reset
  alignas(64) double vtx[kSize], vty[kSize], vtz[kSize];  // tangential relative velocity
};

/// s if keep is 1, +0 if it is 0: bit masks, so that the scan has no branch (a select on a bool is
/// compiled back into one).
inline Vec3 zero_unless(const Vec3& s, unsigned keep) {
  const std::uint64_t m = 0 - static_cast<std::uint64_t>(keep);
  auto masked = [m](double v) { return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) & m); };
  return {masked(s.x), masked(s.y), masked(s.z)};
}

/// Pass 1 for the list entries [k_begin, k_end) of owned particle i (velocity Verlet's springs):
/// touched[k] becomes 1 if the pair overlaps, |x_j − x_i| < R_i + R_j, else 0; a touching entry
/// is appended to the batch with held = the previous flag (its stored spring is valid). `flush`
/// empties a full batch (it is called with b.count set and must leave it 0).
/// (An AVX-512 version with gathered positions was 10 % slower on the chute: a particle has only
/// about four entries, and eight-wide gathers cost more than four scalar loads.)
template <class Flush>
inline void scan_entries(const Vec3* pos, const double* rad, const std::uint32_t* other, std::uint8_t* touched,
                         std::uint32_t i, std::uint32_t k_begin, std::uint32_t k_end, PairBatch& b, Flush&& flush) {
  int count = b.count;
  // The count stays in a register and nothing branches on the verdict (written as selects, the
  // compiler turns the touching test back into a branch, mispredicted for a third of the entries).
  const Vec3 xi = pos[i];
  const double r_i = rad[i];
  for (std::uint32_t k = k_begin; k < k_end; ++k) {
    if (count == PairBatch::kSize) {
      b.count = count;
      flush();
      count = 0;
    }
    const std::uint32_t j = other[k];
    const double rsum = r_i + rad[j];
    const unsigned touching = !(norm2(pos[j] - xi) >= rsum * rsum) ? 1u : 0u;
    b.held[count] = touched[k];
    touched[k] = static_cast<std::uint8_t>(touching);
    b.i[count] = i;
    b.j[count] = j;
    b.k[count] = k;
    count += static_cast<int>(touching);
  }
  b.count = count;
}

/// Pass 3: every pair of the batch. `advance` adds dt v_t to the rotated spring (velocity
/// Verlet); RK4 stages pass false (their spring is advanced by the integrator). Returns whether
/// an overlap exceeds `deep` times the smaller radius of its pair (the engine then stops with the
/// pair named); the test changes no bit of the force.
template <class Law, bool kAdvance>
inline bool evaluate_batch(PairBatch& b, double dt, bool clamp, double deep = INFINITY) {
  const int m = b.count;
  double excess = -INFINITY;  // largest δ − deep × min(R_i, R_j): doubles only, for the vector lanes
#pragma omp simd reduction(max : excess)
  for (int c = 0; c < m; ++c) {
    // Geometry: n from i to j, overlap δ = R_i + R_j − |d| [3.9].
    const double d2 = b.dx[c] * b.dx[c] + b.dy[c] * b.dy[c] + b.dz[c] * b.dz[c];
    const double dist = std::sqrt(d2);
    const double inv = 1.0 / dist;
    const double nx = b.dx[c] * inv, ny = b.dy[c] * inv, nz = b.dz[c] * inv;
    const double delta = (b.ri[c] + b.rj[c]) - dist;
    const double beyond = delta - deep * (b.ri[c] < b.rj[c] ? b.ri[c] : b.rj[c]);
    excess = beyond > excess ? beyond : excess;
    // [3.10]: (v_j − ω_j × R_j n) − (v_i + ω_i × R_i n).
    const double ajx = b.rj[c] * nx, ajy = b.rj[c] * ny, ajz = b.rj[c] * nz;
    const double aix = b.ri[c] * nx, aiy = b.ri[c] * ny, aiz = b.ri[c] * nz;
    const double cjx = b.wjy[c] * ajz - b.wjz[c] * ajy;
    const double cjy = b.wjz[c] * ajx - b.wjx[c] * ajz;
    const double cjz = b.wjx[c] * ajy - b.wjy[c] * ajx;
    const double cix = b.wiy[c] * aiz - b.wiz[c] * aiy;
    const double ciy = b.wiz[c] * aix - b.wix[c] * aiz;
    const double ciz = b.wix[c] * aiy - b.wiy[c] * aix;
    const double vrx = (b.vjx[c] - cjx) - (b.vix[c] + cix);
    const double vry = (b.vjy[c] - cjy) - (b.viy[c] + ciy);
    const double vrz = (b.vjz[c] - cjz) - (b.viz[c] + ciz);
    const double vn = vrx * nx + vry * ny + vrz * nz;
    const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
    // The spring rotated into the tangent plane [3.12], then the law [3.14, 3.15] (laws.hpp).
    double xx, xy, xz;
    rotate_into_tangent_plane(b.sx[c], b.sy[c], b.sz[c], nx, ny, nz, xx, xy, xz);
    if constexpr (kAdvance) {
      xx = xx + dt * vtx;
      xy = xy + dt * vty;
      xz = xz + dt * vtz;
    }
    const LawOutput f = contact_law<Law>(
        {delta, nx, ny, nz, vn, vtx, vty, vtz, xx, xy, xz, b.kn[c], b.kt[c], b.eta_n[c], b.eta_t[c], b.mu[c]}, clamp);
    const double ftx = f.ftx, fty = f.fty, ftz = f.ftz;
    b.nsx[c] = f.sx;
    b.nsy[c] = f.sy;
    b.nsz[c] = f.sz;
    b.fx[c] = f.fx;
    b.fy[c] = f.fy;
    b.fz[c] = f.fz;
    // Torques (R n) × F_t on i and j.
    b.tix[c] = aiy * ftz - aiz * fty;
    b.tiy[c] = aiz * ftx - aix * ftz;
    b.tiz[c] = aix * fty - aiy * ftx;
    b.tjx[c] = ajy * ftz - ajz * fty;
    b.tjy[c] = ajz * ftx - ajx * ftz;
    b.tjz[c] = ajx * fty - ajy * ftx;
    b.vtx[c] = vtx;
    b.vty[c] = vty;
    b.vtz[c] = vtz;
  }
  return excess > 0.0;
}

}  // namespace demix::detail
