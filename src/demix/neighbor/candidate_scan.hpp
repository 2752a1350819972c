#pragma once
// The innermost loop of the neighbour-list build (verlet_list.cpp): which particles of one row of
// cells become list entries of particle i.
//
// Candidates are given in cell order as structure of arrays (x, y, z, r; r < 0 marks a particle
// with prescribed motion) with their local index. Candidate j is kept, in row order, if
//   (j is a ghost or j > i)  — owned pairs once (half list),
//   (i is free or j is)      — no pair of two prescribed particles,
//   |x_j − x_i|² < (R_i + skin + |r_j|)²  — the gap is below the skin.
// Most candidates fail, at random. The scalar version writes every candidate to the next free
// slot and advances only for kept ones (no branch); with AVX-512 eight candidates are tested at
// once and the kept ones compressed into place. Both compute the same squares and sums in the same
// order, so the lists are identical.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "demix/core/vec3.hpp"

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define DEMIX_SIMD_CANDIDATES 1
#else
#define DEMIX_SIMD_CANDIDATES 0
#endif

namespace demix::detail {

/// Whether keep_candidates<true> is compiled (AVX-512 F and VL).
inline constexpr bool kSimdCandidates = DEMIX_SIMD_CANDIDATES != 0;

/// Candidates in cell order (slot s): position, signed radius, local index.
struct CandidateRows {
  const double *x, *y, *z, *r;
  const std::uint32_t* index;
};

/// The particle whose entries are being collected.
struct ScanParticle {
  Vec3 x;
  double reach;  ///< R_i + skin
  std::uint32_t i, n_owned;
  bool free;
};

/// Appends the kept candidates of slots [s_begin, s_end) to dst[used...] (room for s_end − s_begin
/// more is required) and returns the new count.
template <bool kSimd>
std::size_t keep_candidates(const CandidateRows& c, std::uint32_t s_begin, std::uint32_t s_end, const ScanParticle& p,
                            std::uint32_t* dst, std::size_t used) {
  if constexpr (kSimd) {
#if DEMIX_SIMD_CANDIDATES
    const __m512d xx = _mm512_set1_pd(p.x.x), xy = _mm512_set1_pd(p.x.y), xz = _mm512_set1_pd(p.x.z);
    const __m512d ri = _mm512_set1_pd(p.reach);
    const __m256i vi = _mm256_set1_epi32(static_cast<int>(p.i));
    const __m256i vn = _mm256_set1_epi32(static_cast<int>(p.n_owned));
    const __mmask8 free_i = p.free ? 0xFF : 0x00;
    for (std::uint32_t s = s_begin; s < s_end; s += 8) {
      const std::uint32_t left = s_end - s;
      const __mmask8 lanes = left >= 8 ? 0xFF : static_cast<__mmask8>((1u << left) - 1u);
      const __m512d dx = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, c.x + s), xx);
      const __m512d dy = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, c.y + s), xy);
      const __m512d dz = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, c.z + s), xz);
      const __m512d qr = _mm512_maskz_loadu_pd(lanes, c.r + s);
      const __m256i j = _mm256_maskz_loadu_epi32(lanes, c.index + s);
      const __m512d d2 =
          _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
      const __m512d reach = _mm512_add_pd(ri, _mm512_abs_pd(qr));
      const __mmask8 near = _mm512_mask_cmp_pd_mask(lanes, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
      const __mmask8 later =
          _mm256_cmp_epu32_mask(j, vn, _MM_CMPINT_NLT) | _mm256_cmp_epu32_mask(j, vi, _MM_CMPINT_NLE);
      const __mmask8 moving = free_i | _mm512_cmp_pd_mask(qr, _mm512_setzero_pd(), _CMP_NLT_UQ);
      const __mmask8 keep = near & later & moving;
      _mm256_mask_compressstoreu_epi32(dst + used, keep, j);
      used += static_cast<std::size_t>(std::popcount(static_cast<unsigned>(keep)));
    }
    return used;
#endif
  }
  const unsigned free_i = p.free ? 1u : 0u;
  for (std::uint32_t s = s_begin; s < s_end; ++s) {
    const std::uint32_t j = c.index[s];
    const Vec3 d{c.x[s] - p.x.x, c.y[s] - p.x.y, c.z[s] - p.x.z};
    const double reach = p.reach + std::fabs(c.r[s]);
    const unsigned later = (j >= p.n_owned ? 1u : 0u) | (j > p.i ? 1u : 0u);
    const unsigned moving = free_i | (c.r[s] < 0.0 ? 0u : 1u);
    const unsigned near = norm2(d) < reach * reach ? 1u : 0u;
    dst[used] = j;
    used += later & moving & near;
  }
  return used;
}

}  // namespace demix::detail
