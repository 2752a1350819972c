#include "demix/engine/contact_history.hpp"

#include <utility>

#include "demix/core/buffers.hpp"
#include "demix/core/error.hpp"

namespace demix::detail {

namespace {

std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace

void ContactHistory::clear() {
  spring_.clear();
  touched_.clear();
}

void ContactHistory::settle() {
  for (std::size_t k = 0; k < spring_.size(); ++k) {
    if (!touched_[k]) spring_[k] = {};
    touched_[k] = 1;
  }
}

void ContactHistory::rotate(std::uint32_t b, std::uint32_t e, const ImageTransform& t) {
  for (std::uint32_t k = b; k < e; ++k) spring_[k] = t.vector(spring_[k]);
}

void ContactHistory::keep_loaded(const NeighborList& list, const std::int64_t* id, std::size_t n, int threads) {
  const int T = threads;
  reserve_with_headroom(old_first_, n + 1);
  old_first_.resize(n + 1);
  std::uint32_t* of = old_first_.data();
  const std::uint32_t* first = list.first.data();
  const std::uint32_t* other = list.other.data();
  const Vec3* spr = spring_.data();
  const std::uint8_t* touched = touched_.data();
  of[0] = 0;
#pragma omp parallel for num_threads(T) schedule(static) if (T > 1)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) c += touched[k] && spr[k] != Vec3{} ? 1u : 0u;
    of[i + 1] = c;
  }
  for (std::size_t i = 0; i < n; ++i) of[i + 1] += of[i];
  const std::size_t loaded = of[n];
  // Reserved like the list (untouched capacity is not resident), so that no rebuild allocates.
  if (old_partner_.capacity() < loaded) old_partner_.reserve(list.other.capacity());
  if (old_spring_.capacity() < loaded) old_spring_.reserve(list.other.capacity());
  old_partner_.resize(loaded);
  old_spring_.resize(loaded);
  std::uint32_t* partner = old_partner_.data();
  Vec3* ospr = old_spring_.data();
#pragma omp parallel for num_threads(T) schedule(static) if (T > 1)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t e = of[i];
    for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) {
      if (!touched[k] || spr[k] == Vec3{}) continue;
      partner[e] = static_cast<std::uint32_t>(id[other[k]]);
      ospr[e++] = spr[k];
    }
  }
}

void ContactHistory::hand_over(const NeighborList& list, const Particles& P, const std::vector<GhostLink>& ghosts,
                               const std::uint32_t* old_index, bool have_old, int threads) {
  // A pair that does not overlap now would have its spring reset by the next force evaluation
  // anyway: only overlapping pairs need their history.
  const int T = threads;
  const std::size_t n = P.n_owned;
  if (spring_.capacity() < list.size()) spring_.reserve(list.other.capacity());
  if (touched_.capacity() < list.size()) touched_.reserve(list.other.capacity());
  spring_.resize(list.size());
  touched_.resize(list.size());
  const std::uint32_t* first = list.first.data();
  const std::uint32_t* other = list.other.data();
  const std::uint32_t* ofirst = old_first_.data();
  const std::uint32_t* partner = old_partner_.data();
  const Vec3* ospring = old_spring_.data();
  const std::uint32_t* oi = old_index;
  const GhostLink* links = ghosts.data();
  const Vec3* pos = P.pos.data();
  const double* rad = P.radius.data();
  const std::int64_t* id = P.id.data();
  Vec3* spr = spring_.data();
  std::uint8_t* touched = touched_.data();
  auto find = [&](std::uint32_t owner_old, std::uint32_t partner_id) -> const Vec3* {
    for (std::uint32_t e = ofirst[owner_old]; e < ofirst[owner_old + 1]; ++e) {
      if (partner[e] == partner_id) return &ospring[e];
    }
    return nullptr;
  };
#pragma omp parallel for num_threads(T) schedule(static) if (T > 1)
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) {
      Vec3 s{};
      const std::size_t j = other[k];
      const double rs = rad[i] + rad[j];
      const bool overlap = norm2(pos[j] - pos[i]) < rs * rs;  // the next scan's verdict
      touched[k] = overlap ? 1 : 0;
      if (have_old && overlap) {
        const auto a = static_cast<std::uint32_t>(id[i]), b = static_cast<std::uint32_t>(id[j]);
        if (const Vec3* f = find(oi[i], b)) {
          s = *f;
        } else if (j < n) {
          if (const Vec3* r = find(oi[j], a)) s = -*r;
        } else if (const Vec3* r = find(oi[links[j - n].owner], a)) {
          s = -links[j - n].transform.vector(*r);
        }
      }
      spr[k] = s;
    }
  }
}

void ContactHistory::export_to(const NeighborList& list, const Particles& P, std::vector<std::uint64_t>& keys,
                               std::vector<Vec3>& springs) const {
  springs.resize(spring_.size());
  for (std::size_t k = 0; k < spring_.size(); ++k) springs[k] = spring(k);
  keys.clear();
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k)
      keys.push_back(pair_key(P.id[i], P.id[list.other[k]]));
  }
}

void ContactHistory::import_from(const NeighborList& list, const Particles& P, const std::vector<std::uint64_t>& keys,
                                 const std::vector<Vec3>& springs) {
  spring_.assign(list.size(), {});
  touched_.assign(list.size(), 1);  // the saved springs are settled: zero where stale
  std::size_t k = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    for (std::uint32_t e = list.first[i]; e < list.first[i + 1]; ++e, ++k) {
      if (k >= keys.size() || keys[k] != pair_key(P.id[i], P.id[list.other[e]])) {
        throw InputError("the saved neighbour list does not match the rebuilt one (state from another system?)");
      }
      spring_[e] = springs[k];
    }
  }
  if (k != keys.size()) throw InputError("the saved neighbour list has more entries than the rebuilt one");
}

std::size_t ContactHistory::memory_bytes() const {
  return held(spring_) + held(touched_) + held(old_first_) + held(old_partner_) + held(old_spring_);
}

}  // namespace demix::detail
