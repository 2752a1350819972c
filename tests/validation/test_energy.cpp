// Test 3: without damping and friction the dynamics is Hamiltonian; total energy of a dense,
// periodic, polydisperse box must not drift.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../support/systems.hpp"

using namespace demix;

TEST(EnergyConservation, DensePeriodicPolydisperseBoxNoDampingNoFriction) {
  Simulation sim;
  sim.model = test_support::glass_model(1.0, 0.0);
  // 6^3 = 216 spheres of 2 and 3 mm in a 17.4 mm box (solids fraction 0.37), 0.1 m/s, no
  // initial overlaps: every collision starts from contact.
  test_support::fill_lattice(sim, 6, 17.4e-3, 0.1, 0.0, 42);
  sim.dt = 2e-6;
  sim.threads = 1;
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
  std::printf("energy: E0 = %.6e J, relative drift after 1e5 steps %.3e, largest excursion %.3e, "
              "%lld rebuilds, %zu contacts at the end\n",
              e0, drift, worst, static_cast<long long>(sim.rebuild_count()), sim.contact_count());
  EXPECT_LT(std::fabs(drift), 1e-4);
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(sim.rebuild_count(), 10);  // particles really moved through the box
  // Momentum is conserved exactly up to round-off (pair forces are equal and opposite).
  EXPECT_LT(norm(sim.momentum() - p0), 1e-12 * norm(p0) + 1e-15);
}
