// Test 10: two runs with the same thread count give bit-identical states.
#include <gtest/gtest.h>

#include <cstring>

#include "../support/systems.hpp"

using namespace demix;

namespace {

Simulation dense_box(int threads) {
  Simulation sim;
  sim.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sim, 7, 17e-3, 0.2, 50.0, 99);
  sim.gravity = {0, 0, -9.81};
  sim.dt = 1e-6;
  sim.threads = threads;
  sim.setup();
  sim.run(3000);
  return sim;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

TEST(Determinism, SameThreadCountSameBits) {
  for (int threads : {1, 2}) {
    const Simulation a = dense_box(threads), b = dense_box(threads);
    EXPECT_GT(a.rebuild_count(), 1);
    EXPECT_TRUE(same_bits(a.particles.pos, b.particles.pos)) << threads;
    EXPECT_TRUE(same_bits(a.particles.vel, b.particles.vel)) << threads;
    EXPECT_TRUE(same_bits(a.particles.omega, b.particles.omega)) << threads;
  }
}

TEST(Determinism, ThreadCountsAgreeToRoundOff) {
  // Different thread counts sum forces in another order: states agree to round-off only.
  const Simulation a = dense_box(1), b = dense_box(2);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.particles.n_owned; ++i) worst = std::max(worst, norm(a.particles.pos[i] - b.particles.pos[i]));
  EXPECT_LT(worst, 1e-9);
}
