// The step loop does not allocate in steady state (neighbour rebuilds and spatial reordering
// included): every buffer is kept and reused.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../support/systems.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// Counting replacements of the global allocation functions (GCC flags free() on a pointer from a
// replaced operator new as mismatched, which it is not: both sides are replaced here).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

using namespace demix;

TEST(StepLoop, DoesNotAllocateInSteadyState) {
  for (Integrator integ : {Integrator::velocity_verlet, Integrator::rk4}) {
    for (int threads : {1, 2}) {
      System sys;
      EngineOptions opt;
      sys.model = test_support::glass_model(0.9, 0.4);
      test_support::fill_lattice(sys, 5, 14.5e-3, 0.3, 20.0, 5);
      sys.walls.planes.push_back({{0, 0, -1e-3}, {0, 0, 1}, 0, -1, "floor"});
      sys.domain.periodic = {true, true, false};
      sys.gravity = {0, 0, -9.81};
      opt.dt = 2e-6;
      opt.threads = threads;
      opt.integrator = integ;
      Simulation sim(std::move(sys), opt);
      sim.setup();
      sim.run(1500);  // buffers reach their working sizes
      const std::int64_t rebuilds = sim.rebuild_count();
      const long before = g_allocations.load();
      sim.run(1000);
      EXPECT_EQ(g_allocations.load() - before, 0) << "threads " << threads;
      EXPECT_GT(sim.rebuild_count(), rebuilds) << "the measured steps must include rebuilds";
    }
  }
}
