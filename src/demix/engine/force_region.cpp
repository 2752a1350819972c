// The force region: one parallel region per force evaluation that refreshes the ghosts, computes
// the pair contacts in batches, adds the reactions spilled across thread ranges, then the wall
// contacts, gravity and (velocity Verlet) the second half kick. One barrier inside (after the
// ghost refresh) and point-to-point waits for the spills (thread_ranges.hpp): thread wake-ups and
// waits, not arithmetic, limit two threads.
#include <omp.h>
#include <algorithm>

#include "demix/core/buffers.hpp"
#include "demix/engine/pair_batch.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/engine/spring_policy.hpp"

namespace demix {

namespace {

/// Records the deepest pair of a batch relative to the smaller radius in `deep` (called only when
/// evaluate_batch saw an overlap beyond the limit: no cost otherwise).
void note_deep_pair(const detail::PairBatch& b, const std::int64_t* id, DeepContact& deep) {
  for (int c = 0; c < b.count; ++c) {
    const double dist = std::sqrt(b.dx[c] * b.dx[c] + b.dy[c] * b.dy[c] + b.dz[c] * b.dz[c]);
    const double fraction = (b.ri[c] + b.rj[c] - dist) / std::min(b.ri[c], b.rj[c]);
    if (fraction > deep.fraction) deep = {fraction, id[b.i[c]], id[b.j[c]]};
  }
}

/// Where the force region writes: the forces and torques of one thread range, its spill list, and
/// what it records.
struct RangeOutput {
  Vec3* F;
  Vec3* M;
  std::size_t n, b, e;  ///< owned particles; the range [b, e)
  std::vector<detail::Spill>* spill;
  Vec3* applied;  ///< per list entry, if recorded
};

/// The state of the touching pairs of a batch (gather), from the particle arrays and the table of
/// pair parameters.
template <class Springs, class Params>
[[gnu::always_inline]] inline void gather(detail::PairBatch& batch, const Particles& P, const Springs& ps,
                                          const Params& params_of) {
  const Vec3* pos = P.pos.data();
  const Vec3* vel = P.vel.data();
  const Vec3* omg = P.omega.data();
  const double* rad = P.radius.data();
  for (int c = 0; c < batch.count; ++c) {
    const std::size_t i = batch.i[c], j = batch.j[c];
    const Vec3 d = pos[j] - pos[i];
    batch.dx[c] = d.x, batch.dy[c] = d.y, batch.dz[c] = d.z;
    batch.ri[c] = rad[i], batch.rj[c] = rad[j];
    batch.vix[c] = vel[i].x, batch.viy[c] = vel[i].y, batch.viz[c] = vel[i].z;
    batch.vjx[c] = vel[j].x, batch.vjy[c] = vel[j].y, batch.vjz[c] = vel[j].z;
    batch.wix[c] = omg[i].x, batch.wiy[c] = omg[i].y, batch.wiz[c] = omg[i].z;
    batch.wjx[c] = omg[j].x, batch.wjy[c] = omg[j].y, batch.wjz[c] = omg[j].z;
    const Vec3 s = detail::zero_unless(ps.unrotated(batch.k[c]), batch.held[c]);
    batch.sx[c] = s.x, batch.sy[c] = s.y, batch.sz[c] = s.z;
    const PairParams pp = params_of(i, j);
    batch.kn[c] = pp.kn, batch.kt[c] = pp.kt, batch.eta_n[c] = pp.eta_n, batch.eta_t[c] = pp.eta_t, batch.mu[c] = pp.mu;
  }
}

/// Forces, torques and springs of an evaluated batch back in list order (scatter). A partner in
/// the range gets its reaction directly, one of another range through the spill list, a ghost none
/// (its owner gets the pair through its own list entry).
template <class Springs>
[[gnu::always_inline]] inline void scatter(const detail::PairBatch& batch, const Springs& ps, const RangeOutput& out) {
  // The range's pointers and bounds in locals: kept in registers across the stores below (read
  // through `out` they were reloaded, and the function was not inlined: the pair phase of the
  // chute took 9 % longer than with the loop written in place).
  Vec3* const F = out.F;
  Vec3* const M = out.M;
  const std::size_t n = out.n, b = out.b, e = out.e;
  if (Vec3* const applied = out.applied; applied != nullptr) {
    for (int c = 0; c < batch.count; ++c) applied[batch.k[c]] = {batch.fx[c], batch.fy[c], batch.fz[c]};
  }
  for (int c = 0; c < batch.count; ++c) {
    const std::size_t i = batch.i[c], j = batch.j[c];
    ps.store(batch.k[c], {batch.nsx[c], batch.nsy[c], batch.nsz[c]}, {batch.vtx[c], batch.vty[c], batch.vtz[c]});
    const Vec3 f{batch.fx[c], batch.fy[c], batch.fz[c]};
    F[i] += f;
    M[i] += Vec3{batch.tix[c], batch.tiy[c], batch.tiz[c]};
    if (j >= n) continue;
    const Vec3 mj{batch.tjx[c], batch.tjy[c], batch.tjz[c]};
    if (j >= b && j < e) {
      F[j] -= f;
      M[j] += mj;
    } else {
      out.spill->push_back({j, -1.0 * f, mj});
    }
  }
}

/// Pass 1 for an RK4 stage: the springs' own bookkeeping for each verdict (mark), one entry at a
/// time, appending the touching entries of particles [b, e) to the batch.
template <class Springs, class Flush>
void scan_stage_entries(const Particles& P, const NeighborList& list, const Springs& ps, std::size_t b, std::size_t e,
                        detail::PairBatch& batch, Flush&& flush) {
  const Vec3* pos = P.pos.data();
  const double* rad = P.radius.data();
  for (std::size_t i = b; i < e; ++i) {
    const Vec3 xi = pos[i];
    const double ri = rad[i];
    for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k) {
      if (batch.count == detail::PairBatch::kSize) flush();
      const std::uint32_t j = list.other[k];
      const double rsum = ri + rad[j];
      const unsigned touching = !(norm2(pos[j] - xi) >= rsum * rsum) ? 1u : 0u;
      const int c = batch.count;
      batch.held[c] = ps.mark(k, touching);
      batch.i[c] = static_cast<std::uint32_t>(i);
      batch.j[c] = j;
      batch.k[c] = k;
      batch.count = c + static_cast<int>(touching);
    }
  }
}

/// Pass 1 for velocity Verlet over particles [b, e), with the sweep's look-ahead: the sweep meets
/// a partner j > i first from particle ≈ j − lookahead on, so that front's data is fetched now
/// (with a large system it comes from memory, ahead of what the hardware prefetcher fetches), and
/// the springs a few particles ahead. All of it: at 1 M particles the scan stalled on rad[j] and
/// the gather on spc[j] and mot[j] until they were fetched too (+6–9 %).
template <class Flush>
void scan_verlet_entries(const Particles& P, const NeighborList& list, const detail::VerletSprings& ps,
                         const RangeOutput& out, std::size_t ahead, detail::PairBatch& batch, Flush&& flush) {
  const std::size_t n = out.n;
  const Vec3* pos = P.pos.data();
  const Vec3* vel = P.vel.data();
  const Vec3* omg = P.omega.data();
  const double* rad = P.radius.data();
  const int* spc = P.species.data();
  const int* mot = P.motion.data();
  const std::uint32_t* first = list.first.data();
  const std::uint32_t* other = list.other.data();
  for (std::size_t i = out.b; i < out.e; ++i) {
    if (const std::size_t a = i + ahead; a < n) {
      __builtin_prefetch(&pos[a]);
      __builtin_prefetch(&vel[a]);
      __builtin_prefetch(&omg[a]);
      __builtin_prefetch(&rad[a]);
      __builtin_prefetch(&spc[a]);
      __builtin_prefetch(&mot[a]);
      if (a < out.e) {  // forces of another range are that thread's (reactions go to spills)
        __builtin_prefetch(&out.F[a], 1);
        __builtin_prefetch(&out.M[a], 1);
      }
    }
    if (ps.spring != nullptr) __builtin_prefetch(ps.spring + first[std::min(i + 8, n)], 1);  // at most one past the end
    detail::scan_entries(pos, rad, other, ps.touched, static_cast<std::uint32_t>(i), first[i], first[i + 1], batch,
                         flush);
  }
}

}  // namespace

template <class Springs>
void Simulation::compute_forces(Springs pair_springs, Springs wall_springs, bool refresh_ghosts, double kick) {
  with_contact_law(model_.law, [&](auto law) {
    using Law = decltype(law);
    if (opt_.profile) {
      force_region<Law, Springs, true>(pair_springs, wall_springs, refresh_ghosts, kick);
    } else {
      force_region<Law, Springs, false>(pair_springs, wall_springs, refresh_ghosts, kick);
    }
  });
}

WallForceInputs Simulation::wall_inputs(Vec3* applied) const {
  return {walls_, motions_, model_, wall_slot_.data(), gravity_, force_time_, overlap_limit(), applied};
}

template <class Law, class Springs, bool kProfile>
void Simulation::force_region(Springs ps, Springs ws, bool refresh_ghosts, double kick) {
  Particles& P = particles_;
  const std::size_t n = P.n_owned;
  const bool clamp = model_.clamp_normal;
  const int T = threads_;
  const bool table = !model_.per_contact_radii;
  const std::size_t ns = static_cast<std::size_t>(model_.n_species());
  const PairParams* pair_table = pair_table_.data();
  const int* spc = P.species.data();
  const int* mot = P.motion.data();
  // The coefficients of pair (i, j): from the table by species, + n_species if prescribed (no
  // branch), or from each contact's radii and masses.
  auto params_of = [&](std::size_t i, std::size_t j) {
    if (!table) return params(i, j);
    const std::size_t ti = static_cast<std::size_t>(spc[i]) + (mot[i] == kFreeParticle ? 0 : ns);
    const std::size_t tj = static_cast<std::size_t>(spc[j]) + (mot[j] == kFreeParticle ? 0 : ns);
    return pair_table[ti * 2 * ns + tj];
  };
  double advance = 0.0;  // dt of the spring update inside the pair loop (velocity Verlet)
  if constexpr (Springs::kAdvance) advance = ps.dt;
  const std::int64_t epoch = ++force_evaluations_;
  const double limit = overlap_limit();
  for (DeepContact& d : deep_) d = {};
  // The force applied to each contact, kept at this evaluation if asked (contacts() reports it).
  Vec3* applied = nullptr;
  Vec3* applied_walls = nullptr;
  if (record_contact_forces_) {
    reserve_with_headroom(applied_pair_, list_.size());
    applied_pair_.resize(list_.size());
    reserve_with_headroom(applied_wall_, wall_list_.size());
    applied_wall_.resize(wall_list_.size());
    applied = applied_pair_.data();
    applied_walls = applied_wall_.data();
    applied_at_ = epoch;
  }
  const WallForceInputs wall_in = wall_inputs(applied_walls);
  const double fork = PhaseTimer<kProfile>::fork_time();
#pragma omp parallel num_threads(T)
  {
    // Range r runs on thread r mod team (thread_ranges.hpp): on a full team thread t takes range t.
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();
    if (t == 0) ranges_.observe_team(team);
    PhaseTimer<kProfile> timer(prof_, static_cast<std::size_t>(t), fork, StepProfile::ghosts);
    auto barrier = [] {
#pragma omp barrier
      return true;
    };
    if (refresh_ghosts) {
      // Each thread refreshes the ghosts of its own particles (their data is in its cache); the
      // barrier that closes the refresh precedes the pair loop.
      const std::uint32_t* ghost_order = ranges_.ghost_order();
      for (int r = t; r < T; r += team) {
        const auto ru = static_cast<std::size_t>(r);
        for (std::uint32_t k = ranges_.ghost_begin(ru); k < ranges_.ghost_begin(ru + 1); ++k)
          refresh_ghost(ghost_order[k]);
      }
      if (team > 1) {
        timer.close(StepProfile::pairs, barrier);
      } else {
        timer.close(StepProfile::pairs);
      }
    }
    for (int r = t; r < T; r += team) {
      timer.begin(StepProfile::pairs);
      const auto ru = static_cast<std::size_t>(r);
      const RangeOutput out{P.force.data(),
                            P.torque.data(),
                            n,
                            T == 1 ? 0 : ranges_.begin(ru),
                            T == 1 ? n : ranges_.end(ru),
                            T == 1 ? nullptr : &ranges_.spills(ru),
                            applied};
      if (out.spill) out.spill->clear();
      std::fill(out.F + out.b, out.F + out.e, Vec3{});
      std::fill(out.M + out.b, out.M + out.e, Vec3{});
      // Touching pairs are evaluated in batches (pair_batch.hpp): scan, gather, evaluate, scatter.
      detail::PairBatch batch;
      auto flush = [&] {
        gather(batch, P, ps, params_of);
        if (detail::evaluate_batch<Law, Springs::kAdvance>(batch, advance, clamp, limit)) {
          note_deep_pair(batch, P.id.data(), deep_[ru]);
        }
        scatter(batch, ps, out);
        batch.count = 0;
      };
      if constexpr (Springs::kFlagsTouching) {
        scan_verlet_entries(P, list_, ps, out, ranges_.lookahead(), batch, flush);
      } else {
        scan_stage_entries(P, list_, ps, out.b, out.e, batch, flush);
      }
      flush();
      if (T > 1) {
        // This range's pair loop and spill list are done: tell the higher ranges. Its particles
        // that no lower range touches are complete: walls, gravity, kick, while the lower ranges
        // may still be in their pair loops (they read only [b, spill_end)).
        ranges_.publish(ru, epoch);
        const std::size_t s_end = ranges_.spill_end(ru);
        timer.close(StepProfile::walls_kick);
        add_wall_forces_and_gravity<Law>(P, wall_list_, wall_in, ws, s_end, out.e, kick, deep_[ru], false);
        // Reactions spilled onto this range by the lower ranges, once their pair loops are done, in
        // range order (the order of a serial pass over all spill lists, so the sums do not depend
        // on which thread adds them), then walls, gravity and kick of those particles.
        timer.close(StepProfile::spills, [&] {
          ranges_.wait_for_lower(ru, epoch);
          return ru > 0;
        });
        for (std::size_t u = 0; u < ru; ++u) {
          for (const detail::Spill& s : ranges_.spills(u)) {
            if (s.j < out.b || s.j >= s_end) continue;
            out.F[s.j] += s.force;
            out.M[s.j] += s.torque;
          }
        }
        timer.close(StepProfile::walls_kick);
        add_wall_forces_and_gravity<Law>(P, wall_list_, wall_in, ws, out.b, s_end, kick, deep_[ru], true);
      } else {
        timer.close(StepProfile::walls_kick);
        add_wall_forces_and_gravity<Law>(P, wall_list_, wall_in, ws, out.b, out.e, kick, deep_[ru], false);
      }
      timer.close(StepProfile::walls_kick);
    }  // ranges of this thread
    phase_end_[static_cast<std::size_t>(t)] = timer.last_mark();
  }
  if constexpr (kProfile) {
    // The wait at the region's closing barrier: from each thread's end to the join.
    const double join = omp_get_wtime();
    for (int t = 0; t < ranges_.team_seen(); ++t) {
      prof_.wait[static_cast<std::size_t>(t)][StepProfile::walls_kick] +=
          join - phase_end_[static_cast<std::size_t>(t)];
    }
  }
  note_team();
  for (const DeepContact& d : deep_) {
    if (d.fraction > 0.0) stop_deep_overlap();
  }
}

template void Simulation::compute_forces<detail::VerletSprings>(detail::VerletSprings, detail::VerletSprings, bool,
                                                                double);
template void Simulation::compute_forces<detail::StageSprings>(detail::StageSprings, detail::StageSprings, bool,
                                                               double);

}  // namespace demix
