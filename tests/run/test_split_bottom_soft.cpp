// The parallel split-bottom cell sheared with the soft contacts of Table 3.2 (`thesis-soft`,
// dt = 1e-5 s) at V_s = 0.05 m/s: the configuration that aborted (overlap 0.74 R, grains thrown
// out of the bed), shortened to a 10 × 16 mm cross-section with a 12 mm fill, where the abort
// came within 0.2 s of shear. Cause: a grain resting on the base at the split touched a glued bead
// of each half; friction locked it there and the halves closed in on it kinematically (see
// SplitBottomMechanism in test_split_bottom.cpp and docs/validation.md). With the groove along
// the split no grain on the base can touch both halves' beads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "demix/contact/presets.hpp"
#include "demix/scenario/filling.hpp"
#include "demix/scenario/split_bottom.hpp"

using namespace demix;

namespace {

/// Largest pair overlap over the smaller radius (list pairs, ghosts included).
double worst_pair_overlap(const Simulation& sim) {
  const Particles& P = sim.particles();
  const NeighborList& L = sim.neighbor_list();
  double worst = 0.0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    for (std::uint32_t e = L.first[i]; e < L.first[i + 1]; ++e) {
      const std::size_t j = L.other[e];
      const double overlap = P.radius[i] + P.radius[j] - norm(P.pos[j] - P.pos[i]);
      worst = std::max(worst, overlap / std::min(P.radius[i], P.radius[j]));
    }
  }
  return worst;
}

}  // namespace

TEST(ParallelSplitBottomSoft, ShearAtFiveCentimetresPerSecondKeepsOverlapsSmall) {
  for (std::uint64_t seed : {1u, 2u}) {
    System sys;
    EngineOptions opt;
    sys.model = make_preset("thesis-soft").model;
    ParallelSplitBottomSpec spec;
    spec.length_x = 0.010;
    spec.width_y = 0.016;
    spec.speed = 0.05;
    spec.fill.height = 0.012;
    spec.fill.seed = seed;
    const SplitBottomInfo info = build_parallel_split_bottom(spec, sys, 0);
    opt.dt = 1e-5;
    opt.threads = 1;
    opt.warn = [](const std::string&) {};
    Simulation sim(std::move(sys), opt);
    const SettleResult settled = settle(sim, SettleSpec{});
    double worst = 0.0, worst_time = 0.0, top = 0.0;
    const long steps = 150000;  // 1.5 s of shear: each half travels 75 mm, 7.5 periods
    for (long k = 1; k <= steps; ++k) {
      sim.step();
      if (k % 10 != 0) continue;  // a squeeze builds up over milliseconds
      const double w = worst_pair_overlap(sim);
      if (w > worst) worst = w, worst_time = sim.time() - settled.time;
      for (std::size_t i = 0; i < sim.particles().n_owned; ++i) {
        if (sim.particles().is_free(i)) top = std::max(top, sim.particles().pos[i].z);
      }
    }
    std::printf(
        "seed %llu: %zu flowing, %zu glued; largest overlap %.4f R (after %.3f s of shear); highest grain "
        "centre %.1f mm (pour top %.1f mm)\n",
        static_cast<unsigned long long>(seed), info.flowing, info.glued, worst, worst_time, top * 1e3,
        info.pour_top * 1e3);
    EXPECT_LT(worst, 0.1) << "seed " << seed;          // before the groove: 1.17 R (seed 1)
    EXPECT_LT(top, info.pour_top) << "seed " << seed;  // nothing thrown out of the bed
  }
}
