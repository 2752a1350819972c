// The list rebuild and its check: when the displacements since the last build may let a contact
// escape the lists (rebuild_check.hpp), the particles are wrapped into the primary cell, reordered
// in space, the ghosts and both lists are built again, and the contact history is handed over.
// Every pass is split over the engine's threads and gives the same result for every thread count
// (no reductions in floating point): lists and springs do not depend on threads.
#include <omp.h>
#include <algorithm>

#include "demix/core/buffers.hpp"
#include "demix/engine/simulation.hpp"

namespace demix {

bool Simulation::needs_rebuild() const {
  // A reduction over all particles (no early exit: the loop vectorises and splits over threads).
  const std::size_t n = particles_.n_owned;
  const Vec3* x = particles_.pos.data();
  const Vec3* x0 = x_at_build_.data();
  DisplacementBounds moved;  // rebuild_check.hpp
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(merge_bounds : moved) if (threads_ > 1)
  for (std::size_t i = 0; i < n; ++i) moved.add(x[i] - x0[i]);
  return lists_expired(moved);
}

bool Simulation::lists_expired(const DisplacementBounds& moved) const {
  return demix::lists_expired(moved, skin_, !domain_.has_sector(), [&] {
    const std::size_t n = particles_.n_owned;
    const Vec3* x = particles_.pos.data();
    const Vec3* x0 = x_at_build_.data();
    const Vec3 w = moved.centre();
    double far2 = 0.0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : far2) if (threads_ > 1)
    for (std::size_t i = 0; i < n; ++i) far2 = std::max(far2, norm2(x[i] - x0[i] - w));
    return far2;
  });
}

void Simulation::refresh_ghost_copies() {
  // refresh_ghosts, split over the engine's threads (each ghost is written once).
  const std::size_t ng = ghosts_.size();
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
  for (std::size_t g = 0; g < ng; ++g) refresh_ghost(g);
}

void Simulation::wrap_into_primary_cell(bool have_list) {
  // A rotated particle (sector) carries its own springs along: they are stored in its frame.
  Particles& P = particles_;
  const std::size_t n = P.n_owned;
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
  for (std::size_t i = 0; i < n; ++i) {
    const ImageTransform t = domain_.wrap(P.pos[i]);
    if (t.c == 1.0 && t.s == 0.0 && t.shift == Vec3{}) continue;
    P.pos[i] = t.point(P.pos[i]);
    if (t.c != 1.0 || t.s != 0.0) {
      P.vel[i] = t.vector(P.vel[i]);
      P.omega[i] = t.vector(P.omega[i]);
      if (have_list) history_.rotate(list_.first[i], list_.first[i + 1], t);
      wall_list_.rotate(i, t);
    }
  }
}

void Simulation::rebuild() {
  Particles& P = particles_;
  const std::size_t n = P.n_owned;
  const int T = threads_;
  const bool have_list = list_.first.size() == n + 1;
  double mark = opt_.profile ? omp_get_wtime() : 0.0;
  auto part_done = [&](StepProfile::RebuildPart part) {
    if (!opt_.profile) return;
    const double now = omp_get_wtime();
    prof_.rebuild[part] += now - mark;
    mark = now;
  };

  // 1. Wrap owned particles into the primary cell.
  if (domain_.has_periodicity()) wrap_into_primary_cell(have_list);
  part_done(StepProfile::wrap);

  // 2. Keep the loaded springs of both lists for the hand-over.
  if (have_list) history_.keep_loaded(list_, P.id.data(), n, T);
  wall_list_.keep_for_hand_over();
  part_done(StepProfile::keep_springs);

  // 3. Reorder in space (locality of the force loop), then ghosts and the new lists.
  P.drop_ghosts();
  const bool reorder = opt_.sort_every > 0 && rebuilds_ % opt_.sort_every == 0;
  if (reorder) {
    spatial_order(P, cutoff_, order_, list_.scratch, domain_.periodic, T);
    P.permute(order_, T);
  }
  if (have_list) {
    reserve_with_headroom(old_index_, n);
    old_index_.resize(n);
    std::uint32_t* oi = old_index_.data();
    const std::size_t* order = order_.data();
#pragma omp parallel for num_threads(T) schedule(static) if (T > 1)
    for (std::size_t k = 0; k < n; ++k) oi[k] = static_cast<std::uint32_t>(reorder ? order[k] : k);
  }
  part_done(StepProfile::sort);
  make_ghosts(P, domain_, cutoff_, ghosts_);
  part_done(StepProfile::make_ghosts);
  build_neighbor_list(P, skin_, list_, T, domain_.periodic);
  part_done(StepProfile::neighbor_list);
  const std::uint32_t* oi = old_index_.data();
  wall_list_.build(P, walls_, skin_, T, [&](std::size_t i, std::size_t w) {
    return have_list ? wall_list_.previous_spring(oi[i], w) : Vec3{};
  });
  part_done(StepProfile::wall_list);

  // 4. Springs of the pairs that persist (contact_history.hpp), the build's positions, and the
  //    thread ranges of the new list.
  history_.hand_over(list_, P, ghosts_, oi, have_list, T);
  x_at_build_.resize(n);
  {
    Vec3* dst = x_at_build_.data();
    const Vec3* src = P.pos.data();
#pragma omp parallel for num_threads(T) schedule(static) if (T > 1)
    for (std::size_t i = 0; i < n; ++i) dst[i] = src[i];
  }
  ranges_.split(list_, ghosts_, n);
  part_done(StepProfile::hand_over);
  if (opt_.profile) ++prof_.rebuilds;
  ++rebuilds_;
}

}  // namespace demix
