// Test 3: without damping and friction the dynamics is Hamiltonian; total energy of a dense,
// periodic, polydisperse box must not drift.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "../support/systems.hpp"
#include "demix/scenario/packing.hpp"

using namespace demix;

TEST(EnergyConservation, DensePeriodicPolydisperseBoxNoDampingNoFriction) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(1.0, 0.0);
  // 400 spheres of 2 and 3 mm (±10 %), 50/50 by number, packed without overlap at solids
  // fraction 0.62 in a periodic box by overlap relaxation, then compressed affinely by 0.5 % in
  // length (f = 0.63, near jamming): a dense elastic packing whose contacts persist, with random
  // velocities of 0.05 m/s on top.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double volume = 0.0;
  std::vector<double> radii;
  for (int i = 0; i < 400; ++i) {
    radii.push_back((i % 2 ? 1.5e-3 : 1e-3) * (0.9 + 0.2 * u(rng)));
    volume += 4.0 / 3.0 * M_PI * std::pow(radii.back(), 3);
  }
  const double box = std::cbrt(volume / 0.62);
  for (int i = 0; i < 400; ++i) {
    sys.particles.add(i, i % 2, radii[static_cast<std::size_t>(i)],
                      sphere_mass(2520.0, radii[static_cast<std::size_t>(i)]),
                      {box * u(rng), box * u(rng), box * u(rng)},
                      {0.05 * (2 * u(rng) - 1), 0.05 * (2 * u(rng) - 1), 0.05 * (2 * u(rng) - 1)});
  }
  sys.domain.periodic = {true, true, true};
  sys.domain.hi = {box, box, box};
  relax_overlaps(sys.particles, sys.domain, {}, sys.domain.hi, 1e-6, 100000);
  const double squeeze = 0.995;
  for (Vec3& x : sys.particles.pos) x *= squeeze;
  sys.domain.hi = squeeze * sys.domain.hi;
  opt.dt = 1e-6;  // ≈ 100 steps per contact at the speeds the released elastic energy gives
  opt.threads = 1;
  Simulation sim(std::move(sys), opt);
  sim.setup();
  const double e0 = test_support::total_energy(sim);
  const Vec3 p0 = sim.momentum();
  double worst = 0.0;
  const int blocks = 100, per_block = 1000;  // 1e5 steps
  for (int b = 0; b < blocks; ++b) {
    sim.run(per_block);
    worst = std::max(worst, std::fabs(test_support::total_energy(sim) / e0 - 1.0));
  }
  const double drift = test_support::total_energy(sim) / e0 - 1.0;
  std::printf(
      "energy: E0 = %.6e J, relative drift after 1e5 steps %.3e, largest excursion %.3e, "
      "%lld rebuilds, %zu contacts at the end\n",
      e0, drift, worst, static_cast<long long>(sim.rebuild_count()), sim.contact_count());
  EXPECT_LT(std::fabs(drift), 1e-4);
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(sim.rebuild_count(), 10);    // particles really moved
  EXPECT_GT(sim.contact_count(), 200u);  // and the box is dense: most spheres touch
  // Momentum is conserved exactly up to round-off (pair forces are equal and opposite).
  EXPECT_LT(norm(sim.momentum() - p0), 1e-12 * norm(p0) + 1e-15);
}
