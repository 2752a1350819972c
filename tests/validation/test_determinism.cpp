// Test 10: two runs with the same thread count give bit-identical states.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "../support/systems.hpp"

using namespace demix;

namespace {

Simulation dense_box(int threads, bool profile = false) {
  System sys;
  EngineOptions opt;
  opt.profile = profile;
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 7, 17e-3, 0.2, 50.0, 99);
  sys.gravity = {0, 0, -9.81};
  opt.dt = 1e-6;
  opt.threads = threads;
  // Seven sites per side: like species meet across the periodic faces, up to 0.56 R deep at the
  // start (the engine's limit is lifted: this box tests bits, not physics).
  opt.max_overlap_fraction = 0.0;
  Simulation sim(std::move(sys), opt);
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
    EXPECT_TRUE(same_bits(a.particles().pos, b.particles().pos)) << threads;
    EXPECT_TRUE(same_bits(a.particles().vel, b.particles().vel)) << threads;
    EXPECT_TRUE(same_bits(a.particles().omega, b.particles().omega)) << threads;
  }
}

TEST(Determinism, ThreadCountsAgreeToRoundOff) {
  // Different thread counts sum forces in another order: states agree to round-off only.
  const Simulation a = dense_box(1), b = dense_box(2);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.particles().n_owned; ++i)
    worst = std::max(worst, norm(a.particles().pos[i] - b.particles().pos[i]));
  EXPECT_LT(worst, 1e-9);
}

TEST(StepProfile, ChangesNoBitAndAccountsForAllTimeOfEveryThread) {
  for (int threads : {1, 2}) {
    const Simulation plain = dense_box(threads), timed = dense_box(threads, true);
    EXPECT_TRUE(same_bits(plain.particles().pos, timed.particles().pos)) << threads;
    EXPECT_TRUE(same_bits(plain.particles().vel, timed.particles().vel)) << threads;
    const StepProfile& p = timed.step_profile();
    ASSERT_EQ(p.threads, threads);
    EXPECT_EQ(p.steps, 3000);
    EXPECT_EQ(p.rebuilds, timed.rebuild_count());  // the set-up's build included
    // Every thread is in each parallel region from the master's fork to its join: its wake-up,
    // work and waits add up to the same time for every thread.
    std::vector<double> total(static_cast<std::size_t>(threads), 0.0);
    for (std::size_t t = 0; t < total.size(); ++t) {
      total[t] = p.wake[t];
      for (int f = 0; f < StepProfile::n_phases; ++f) {
        EXPECT_GE(p.work[t][f], 0.0);
        EXPECT_GE(p.wait[t][f], 0.0);
        total[t] += p.work[t][f] + p.wait[t][f];
      }
    }
    EXPECT_GT(p.work[0][StepProfile::pairs], 0.0);
    EXPECT_NEAR(total.back(), total.front(), 1e-9 * total.front()) << threads;
    double rebuild = 0.0;
    for (double r : p.rebuild) rebuild += r;
    EXPECT_GT(rebuild, 0.0);
  }
}

TEST(ContactHistory, SurvivesRebuildsReorderingAndWrapping) {
  // The same frictional, damped, periodic box once with a wide skin (few rebuilds, no reordering)
  // and once with a skin so thin that the list is rebuilt — and the particles reordered and
  // wrapped — nearly every step. Springs handed over by id give the same trajectories up to
  // round-off; a lost or misassigned spring would change them at the first rebuild.
  auto run = [](double skin, int sort_every) {
    System sys;
    EngineOptions opt;
    sys.model = test_support::glass_model(0.9, 0.4);
    test_support::fill_lattice(sys, 5, 14.5e-3, 0.3, 30.0, 17);
    sys.gravity = {0, 0, -9.81};
    opt.dt = 2e-6;
    opt.threads = 1;
    opt.skin = skin;
    opt.sort_every = sort_every;
    Simulation sim(std::move(sys), opt);
    sim.setup();
    sim.run(1500);
    return sim;
  };
  const Simulation few = run(1.5e-3, 0), many = run(2e-6, 1);
  EXPECT_LT(few.rebuild_count(), 40);
  EXPECT_GT(many.rebuild_count(), 1000);
  double worst = 0.0, spin = 0.0;
  std::size_t sticking = 0;
  for (std::size_t k = 0; k < few.particles().n_owned; ++k) {
    const long i = many.local_index(few.particles().id[k]);
    ASSERT_GE(i, 0);
    Vec3 d = few.particles().pos[k] - many.particles().pos[static_cast<std::size_t>(i)];
    for (int a = 0; a < 3; ++a) d[a] -= 14.5e-3 * std::round(d[a] / 14.5e-3);  // wrapped in one run only
    worst = std::max(worst, norm(d));
    spin = std::max(spin, norm(few.particles().omega[k] - many.particles().omega[static_cast<std::size_t>(i)]));
  }
  for (const ContactRecord& c : few.contacts()) sticking += norm(c.spring) > 0.0;
  EXPECT_GT(sticking, 20u);  // springs were really loaded
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(spin, 1e-6);
}
