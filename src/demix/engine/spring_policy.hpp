#pragma once
// How an integrator treats the tangential springs [3.12] during a force evaluation (internal to
// the engine). The force region (force_region.cpp) is written once over a spring policy:
//   - velocity Verlet (VerletSprings): the spring is rotated into the current tangent plane and
//     advanced by v_t dt inside the pair loop; a separated pair's spring is not reset but flagged
//     stale (touched = 0), which costs the scan a byte per entry instead of a 24-byte write;
//   - an RK4 stage (StageSprings): the spring is part of the state, ξ = ξ_0 + h k_prev, its rate is
//     v_t, and the first stage applies the Coulomb reset and the reset on separation to ξ_0.
#include <concepts>
#include <cstddef>
#include <cstdint>

#include "demix/contact/laws.hpp"
#include "demix/core/vec3.hpp"
#include "demix/engine/pair_batch.hpp"

namespace demix::detail {

/// What the force region asks of a spring policy, for list (or wall) entry k:
///   kAdvance        — the pair loop adds dt v_t to the rotated spring itself (evaluate_batch);
///   kFlagsTouching  — the pair scan only flags entries (scan_entries) instead of calling mark();
///   load(k, n, vt)  — the spring the law sees, in the tangent plane of n;
///   unrotated(k)    — the spring load() rotates (the batched pair loop rotates it itself);
///   store(k, s, vt) — the law's spring after the Coulomb reset, and the tangential velocity;
///   separated(k)    — the entry does not touch at this evaluation;
///   mark(k, t)      — the scan's verdict t (1: touching); returns 1 if the stored spring holds.
template <class S>
concept SpringPolicy = requires(const S s, std::size_t k, const Vec3& v, unsigned t) {
  { S::kAdvance } -> std::convertible_to<bool>;
  { S::kFlagsTouching } -> std::convertible_to<bool>;
  { s.load(k, v, v) } -> std::same_as<Vec3>;
  { s.unrotated(k) } -> std::same_as<Vec3>;
  s.store(k, v, v);
  s.separated(k);
  { s.mark(k, t) } -> std::same_as<unsigned>;
};

/// Velocity Verlet's springs. Pair springs come with `touched` (ContactHistory): a separated
/// pair's spring is ignored rather than reset (wall springs: touched = nullptr).
struct VerletSprings {
  static constexpr bool kAdvance = true;
  static constexpr bool kFlagsTouching = true;
  Vec3* spring;
  std::uint8_t* touched;
  double dt;
  Vec3 load(std::size_t k, const Vec3& n, const Vec3& vt) const {
    return rotate_spring_into_plane(spring[k], n) + dt * vt;
  }
  Vec3 unrotated(std::size_t k) const { return spring[k]; }
  void store(std::size_t k, const Vec3& s, const Vec3& /*vt*/) const { spring[k] = s; }
  void separated(std::size_t k) const { spring[k] = {}; }
  unsigned mark(std::size_t k, unsigned touching) const {
    const unsigned held = touched[k];
    touched[k] = static_cast<std::uint8_t>(touching);
    return held;
  }
};

/// An RK4 stage's springs: base ξ_0, the previous stage's rate (slope) and this stage's (rate).
struct StageSprings {
  static constexpr bool kAdvance = false;
  static constexpr bool kFlagsTouching = false;
  Vec3* base;
  const Vec3* slope;
  Vec3* rate;
  double h;
  bool first;
  Vec3 load(std::size_t k, const Vec3& n, const Vec3& /*vt*/) const {
    return rotate_spring_into_plane(unrotated(k), n);
  }
  Vec3 unrotated(std::size_t k) const { return first ? base[k] : base[k] + h * slope[k]; }
  void store(std::size_t k, const Vec3& s, const Vec3& vt) const {
    rate[k] = vt;
    if (first) base[k] = s;
  }
  void separated(std::size_t k) const {
    rate[k] = {};
    if (first) base[k] = {};
  }
  /// Springs of separated pairs are reset (RK4 keeps every spring valid: the step settles them).
  unsigned mark(std::size_t k, unsigned touching) const {
    rate[k] = {};  // a touching pair's rate is stored after its evaluation
    if (first) base[k] = zero_unless(base[k], touching);
    return 1u;
  }
};

static_assert(SpringPolicy<VerletSprings> && SpringPolicy<StageSprings>);

}  // namespace demix::detail
