#pragma once
// Contact history of the particle pairs: the tangential spring δ_t = ∫ v_t dt [3.12] of every
// neighbour-list entry, and its hand-over from one list build to the next.
//
// Entry k of the half list (owned i, partner j > i, or a ghost j) holds the spring from i's view:
// the force on i is k_t δ^c ξ_ij + …, and ξ_ji = −ξ_ij. A spring lives in the frame of the particle
// whose entry holds it; a ghost sits in i's frame as transform(owner). Across a rebuild a pair may
// be listed the other way round (after a reorder j's entry holds it), or through another image
// (a periodic or sector face): hand_over() finds the previous spring under either order and
// rotates it by the ghost's image transform, ξ_ij = −R ξ_ji.
//
// Velocity Verlet does not reset the spring of a separated pair: the pair scan flags each entry
// (touched = 1 if it overlapped at the last force evaluation), and a stale spring counts as zero.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "demix/boundary/periodic.hpp"
#include "demix/core/particles.hpp"
#include "demix/core/vec3.hpp"
#include "demix/neighbor/verlet_list.hpp"

namespace demix::detail {

class ContactHistory {
 public:
  std::size_t size() const { return spring_.size(); }
  /// The spring of entry k: zero where stale.
  Vec3 spring(std::size_t k) const { return touched_[k] ? spring_[k] : Vec3{}; }
  /// Raw springs and flags, aligned with the list's entries (the force region's view).
  Vec3* springs() { return spring_.data(); }
  std::uint8_t* touched() { return touched_.data(); }
  std::vector<Vec3>& spring_vector() { return spring_; }
  std::size_t capacity() const { return spring_.capacity(); }

  void clear();
  /// Every entry's spring valid (stale ones zeroed) and flagged held: RK4 integrates them all.
  void settle();
  /// A particle rotated into the primary sector (boundary wrap): its entries [b, e) rotate with it.
  void rotate(std::uint32_t b, std::uint32_t e, const ImageTransform& t);

  /// Before a rebuild: keeps the loaded springs of `list` (non-zero and not stale) with the global
  /// id of the partner, compacted per owned particle.
  void keep_loaded(const NeighborList& list, const std::int64_t* id, std::size_t n, int threads);
  /// After it: the spring of each entry of the new `list` whose pair overlaps now — its previous
  /// entry (id_i, id_j) of i's old index, else j's reverse entry negated, through j's image transform
  /// for a ghost — and zero for the others. old_index[i] is particle i's index before the rebuild.
  /// have_old: false at the first build (every spring zero).
  void hand_over(const NeighborList& list, const Particles& P, const std::vector<GhostLink>& ghosts,
                 const std::uint32_t* old_index, bool have_old, int threads);
  /// The checkpoint's part: per list entry (id_i << 32 | id_j) and its spring (zero where stale).
  void export_to(const NeighborList& list, const Particles& P, std::vector<std::uint64_t>& keys,
                 std::vector<Vec3>& springs) const;
  /// A resumed run: the saved springs onto the rebuilt `list`, every entry held. Throws InputError
  /// when the saved keys are not those of `list` (a state from another system).
  void import_from(const NeighborList& list, const Particles& P, const std::vector<std::uint64_t>& keys,
                   const std::vector<Vec3>& springs);

  std::size_t memory_bytes() const;

 private:
  std::vector<Vec3> spring_;
  std::vector<std::uint8_t> touched_;
  // Kept at the last keep_loaded(): [old_first_[i], old_first_[i+1]) are the loaded springs of the
  // particle of old index i, with their partner's id.
  std::vector<std::uint32_t> old_first_, old_partner_;
  std::vector<Vec3> old_spring_;
};

}  // namespace demix::detail
