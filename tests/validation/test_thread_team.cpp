// An OpenMP team smaller than the thread count the engine was set up for (OMP_THREAD_LIMIT,
// OMP_DYNAMIC, or step() called inside a parallel region) must change nothing but the speed: the
// engine's particle ranges are fixed at a rebuild, and a short team covers all of them.
//
// This executable is registered twice: as is, and with OMP_THREAD_LIMIT=1 in its environment
// (tests/validation/CMakeLists.txt), where every parallel region has one thread.
#include <gtest/gtest.h>

#include <omp.h>
#include <cstring>
#include <string>
#include <vector>

#include "../support/systems.hpp"

using namespace demix;

namespace {

struct Outcome {
  std::vector<Vec3> pos, vel, omega;
  std::vector<std::string> warnings;
  std::int64_t rebuilds = 0;
};

/// A dense, frictional, damped periodic box under gravity (many contacts across the thread
/// ranges), run for `steps` with `threads` engine threads; `wrap` runs the steps (default: plain).
template <class Wrap>
Outcome dense_box(int threads, Integrator integrator, Wrap wrap) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 6, 15e-3, 0.3, 50.0, 5);
  sys.gravity = {0, 0, -9.81};
  opt.dt = 1e-6;
  opt.threads = threads;
  opt.integrator = integrator;
  Outcome out;
  opt.warn = [&](const std::string& m) { out.warnings.push_back(m); };
  Simulation sim(std::move(sys), opt);
  wrap([&] {
    sim.setup();
    sim.run(integrator == Integrator::rk4 ? 400 : 1500);
  });
  out.pos.assign(sim.particles().pos.begin(), sim.particles().pos.begin() + static_cast<long>(sim.particles().n_owned));
  out.vel.assign(sim.particles().vel.begin(), sim.particles().vel.begin() + static_cast<long>(sim.particles().n_owned));
  out.omega.assign(sim.particles().omega.begin(),
                   sim.particles().omega.begin() + static_cast<long>(sim.particles().n_owned));
  out.rebuilds = sim.rebuild_count();
  return out;
}

Outcome dense_box(int threads, Integrator integrator = Integrator::velocity_verlet) {
  return dense_box(threads, integrator, [](auto&& go) { go(); });
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

double worst_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double w = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) w = std::max(w, norm(a[i] - b[i]));
  return w;
}

bool warned_about_team(const Outcome& o) {
  for (const std::string& w : o.warnings) {
    if (w.find("OpenMP team") != std::string::npos) return true;
  }
  return false;
}

/// The state agrees with the one-thread run to round-off (different summation orders), and,
/// where a full team was available, bit for bit with the run on a full team of `threads`.
void expect_correct(const Outcome& short_team, int threads, Integrator integrator, bool full_team_available) {
  const Outcome one = dense_box(1, integrator);
  EXPECT_GT(one.rebuilds, 1);
  EXPECT_LT(worst_difference(short_team.pos, one.pos), 1e-9);
  EXPECT_LT(worst_difference(short_team.vel, one.vel), 1e-6);
  if (full_team_available) {
    const Outcome full = dense_box(threads, integrator);
    EXPECT_FALSE(warned_about_team(full));
    EXPECT_TRUE(same_bits(short_team.pos, full.pos));
    EXPECT_TRUE(same_bits(short_team.vel, full.vel));
    EXPECT_TRUE(same_bits(short_team.omega, full.omega));
  }
}

bool thread_limited() { return omp_get_thread_limit() < 2; }

}  // namespace

TEST(ThreadTeam, StepInsideAParallelRegion) {
  // A parameter sweep (or Python) may call step() from its own parallel region: nested regions
  // get one thread each.
  for (Integrator integ : {Integrator::velocity_verlet, Integrator::rk4}) {
    const Outcome o = dense_box(2, integ, [](auto&& go) {
#pragma omp parallel num_threads(2)
      {
#pragma omp single
        go();
      }
    });
    EXPECT_TRUE(warned_about_team(o) || thread_limited());
    expect_correct(o, 2, integ, !thread_limited());
  }
}

TEST(ThreadTeam, DynamicTeams) {
  // OMP_DYNAMIC lets the runtime give a region fewer threads than asked: with more threads than
  // processors it does.
  const int threads = omp_get_num_procs() + 1;
  const int was = omp_get_dynamic();
  omp_set_dynamic(1);
  const Outcome o = dense_box(threads);
  omp_set_dynamic(was);
  EXPECT_TRUE(warned_about_team(o));
  expect_correct(o, threads, Integrator::velocity_verlet, !thread_limited());
}

TEST(ThreadTeam, ThreadLimit) {
  // Under OMP_THREAD_LIMIT=1 (the second registration of this test) every region has one thread;
  // without it, this compares a two-thread run with itself and the one-thread run.
  const Outcome o = dense_box(2);
  EXPECT_EQ(warned_about_team(o), thread_limited());
  expect_correct(o, 2, Integrator::velocity_verlet, !thread_limited());
}
