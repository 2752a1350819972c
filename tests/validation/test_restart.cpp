// Restart: N steps, save, resume in a fresh Simulation, N steps equals 2N steps bit for bit
// (issue: scenarios, test 3), for a walled periodic box and a rotating sector cell, with both
// integrators and 1 and 2 threads.
// Also: each velocity-Verlet kick uses the complete force (the kick runs inside the force region).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>

#include "../support/systems.hpp"
#include "../support/temp_path.hpp"
#include "demix/core/error.hpp"
#include "demix/io/checkpoint.hpp"

using namespace demix;

namespace {

/// A frictional box, periodic in x and y, on a floor, under gravity.
void walled_box(System& sys) {
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 5, 14.5e-3, 0.3, 30.0, 3);
  sys.domain.periodic = {true, true, false};
  sys.walls.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0, -1, "floor"});
  sys.gravity = {0, 0, -9.81};
}

/// A sector (Θ = π/8) between two cylinders; a glued layer and the inner wall rotate.
void rotating_sector(System& sys) {
  sys.model = test_support::glass_model(0.9, 0.4);
  const double theta = M_PI / 8, ri = 0.03, ro = 0.05;
  sys.domain.sector_angle = theta;
  sys.domain.sector_inner_radius = ri;
  sys.motions.push_back(Motion::rotating(10.0));
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::int64_t id = 0;
  // Glued layer on the base: a polar grid of fixed 2 mm beads rotating with motion 0.
  for (double r = ri + 1.2e-3; r < ro - 1.2e-3; r += 2.1e-3) {
    const int n = static_cast<int>(theta * r / 2.1e-3);
    for (int k = 0; k < n; ++k) {
      const double a = (k + 0.5) * theta / n;
      sys.particles.add(id++, 0, 1e-3, sphere_mass(2520.0, 1e-3), {r * std::cos(a), r * std::sin(a), 1e-3}, {}, {}, 0);
    }
  }
  // Free spheres above, on a jittered polar lattice.
  for (int layer = 0; layer < 3; ++layer) {
    for (double r = ri + 2e-3; r < ro - 2e-3; r += 3.4e-3) {
      const int n = static_cast<int>(theta * r / 3.4e-3);
      for (int k = 0; k < n; ++k) {
        const double a = (k + 0.5) * theta / n;
        const int s = (layer + k) % 2;
        const double rad = (s ? 1.5e-3 : 1e-3) * (0.95 + 0.1 * u(rng));
        sys.particles.add(id++, s, rad, sphere_mass(2520.0, rad),
                          {r * std::cos(a), r * std::sin(a), 3.6e-3 + 3.4e-3 * layer}, {0.05 * u(rng), 0, 0});
      }
    }
  }
  sys.walls.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0, -1, "base"});
  sys.walls.cylinders.push_back({{0, 0, 0}, {0, 0, 1}, ri, false, 0, 0, "inner, rotating"});
  sys.walls.cylinders.push_back({{0, 0, 0}, {0, 0, 1}, ro, true, 0, -1, "outer"});
  sys.gravity = {0, 0, -9.81};
}

bool same(const std::vector<Vec3>& a, const std::vector<Vec3>& b, std::size_t n) {
  return std::memcmp(a.data(), b.data(), n * sizeof(Vec3)) == 0;
}

}  // namespace

TEST(Restart, ContinuesBitForBit) {
  const std::vector<std::pair<const char*, std::function<void(System&)>>> systems = {
      {"walled periodic box", walled_box}, {"rotating sector", rotating_sector}};
  for (const auto& [name, build] : systems) {
    for (Integrator integ : {Integrator::velocity_verlet, Integrator::rk4}) {
      for (int threads : {1, 2}) {
        const int n_steps = integ == Integrator::rk4 ? 200 : 500;
        auto configure = [&] {
          System sys;
          build(sys);
          EngineOptions opt;
          opt.dt = 2e-6;
          opt.threads = threads;
          opt.integrator = integ;
          return Simulation(std::move(sys), opt);
        };
        Simulation ref = configure();
        ref.setup();
        ref.run(2 * n_steps);

        Simulation first = configure();
        first.setup();
        first.run(n_steps);
        const EngineState state = first.export_state();
        Particles saved = first.particles();
        saved.drop_ghosts();

        Simulation resumed = configure();
        resumed.resume(saved, state);
        resumed.run(n_steps);

        const std::size_t n = ref.particles().n_owned;
        EXPECT_GT(ref.rebuild_count(), first.rebuild_count())
            << name << " threads " << threads;  // rebuilds after the restart
        EXPECT_TRUE(same(ref.particles().pos, resumed.particles().pos, n)) << name << " threads " << threads;
        EXPECT_TRUE(same(ref.particles().vel, resumed.particles().vel, n)) << name << " threads " << threads;
        EXPECT_TRUE(same(ref.particles().omega, resumed.particles().omega, n)) << name << " threads " << threads;
        EXPECT_EQ(ref.time(), resumed.time());
      }
    }
  }
}

TEST(Restart, CheckpointFileRoundTripIsBitExact) {
  // The same through an HDF5 checkpoint file; a truncated file is refused with its name.
  // Without particles: read_checkpoint loads them.
  auto configure = [](bool with_particles) {
    System sys;
    walled_box(sys);
    if (!with_particles) sys.particles = Particles{};
    EngineOptions opt;
    opt.dt = 2e-6;
    opt.threads = 2;
    return Simulation(std::move(sys), opt);
  };
  Simulation ref = configure(true);
  ref.setup();
  ref.run(1000);
  Simulation first = configure(true);
  first.setup();
  first.run(500);
  const std::string path = demix::test_support::unique_temp_path("demix-test-checkpoint").string() + ".h5";
  write_checkpoint(first, path);
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
    const std::string name = e.path().filename().string();
    EXPECT_FALSE(name.starts_with("demix-test-checkpoint.h5.") && name.ends_with(".tmp")) << name << " left behind";
  }
  Simulation resumed = configure(false);
  read_checkpoint(resumed, path);
  resumed.run(500);
  const std::size_t n = ref.particles().n_owned;
  EXPECT_TRUE(same(ref.particles().pos, resumed.particles().pos, n));
  EXPECT_TRUE(same(ref.particles().vel, resumed.particles().vel, n));
  EXPECT_TRUE(same(ref.particles().omega, resumed.particles().omega, n));

  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size / 2);
  Simulation broken = configure(false);
  try {
    read_checkpoint(broken, path);
    ADD_FAILURE() << "a truncated checkpoint was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(VelocityVerlet, EachKickUsesTheCompleteForce) {
  // The second half kick runs in the force region, particle by particle, as soon as that
  // particle's force is complete (spills of other threads included): a step must be exactly
  // velocity Verlet's two half kicks [3.3] with the forces before and after it, bit for bit, with
  // ghosts, rebuilds and reordering, prescribed motion, a moving wall, and two threads.
  const std::vector<std::pair<const char*, std::function<void(System&)>>> systems = {
      {"walled periodic box", walled_box}, {"rotating sector", rotating_sector}};
  for (const auto& [name, build] : systems) {
    for (int threads : {1, 2}) {
      System sys;
      build(sys);
      EngineOptions opt;
      opt.dt = 2e-6;
      opt.threads = threads;
      Simulation sim(std::move(sys), opt);
      sim.setup();
      std::size_t exact = 0, free = 0;
      for (int step = 0; step < 600; ++step) {
        const Particles before = sim.particles();
        sim.step();
        const Particles& P = sim.particles();
        for (std::size_t k = 0; k < before.n_owned; ++k) {
          const auto i = static_cast<std::size_t>(sim.local_index(before.id[k]));  // a rebuild may reorder
          if (!P.is_free(i)) continue;
          ++free;
          const double h = 0.5 * sim.dt() * P.inv_mass[i];
          const double hr = 0.5 * sim.dt() * P.inv_inertia[i];
          const Vec3 v = (before.vel[k] + h * before.force[k]) + h * P.force[i];
          const Vec3 w = (before.omega[k] + hr * before.torque[k]) + hr * P.torque[i];
          exact += std::memcmp(&v, &P.vel[i], sizeof(Vec3)) == 0 && std::memcmp(&w, &P.omega[i], sizeof(Vec3)) == 0;
        }
      }
      EXPECT_GT(sim.rebuild_count(), 2) << name;
      EXPECT_GT(free, 0u);
      EXPECT_EQ(exact, free) << name << " threads " << threads;
    }
  }
}
