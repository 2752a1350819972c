// The contacts a run reports (snapshots, contact stress [6.23], thermo counts) are the contacts
// the step computed: with record_contact_forces the force of each record is the one the step
// applied, so that the records of a particle add up, with gravity, to the force that moved it —
// bit for bit up to the order of the sum. A pair through a periodic face is one contact.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "../support/systems.hpp"

using namespace demix;

namespace {

/// A frictional box, periodic in x and y, pressed onto a floor by a strong gravity (500 m/s²: it
/// packs within the run), after `steps`.
Simulation settling_box(int threads, int steps) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  test_support::fill_lattice(sys, 6, 16e-3, 0.4, 60.0, 13);
  sys.domain.periodic = {true, true, false};
  sys.walls.planes.push_back({{0, 0, -0.3e-3}, {0, 0, 1}, 0, -1, "floor"});  // the lowest layer falls onto it
  sys.gravity = {0, 0, -500.0};
  opt.dt = 2e-6;
  opt.threads = threads;
  Simulation sim(std::move(sys), opt);
  sim.record_contact_forces(true);
  sim.set_warning_sink([](const std::string&) {});
  sim.setup();
  sim.run(steps);
  return sim;
}

}  // namespace

TEST(ContactRecords, ForcesAreThoseTheStepApplied) {
  for (int threads : {1, 2}) {
    const Simulation sim = settling_box(threads, 3000);
    const Particles& P = sim.particles();
    std::vector<Vec3> total(P.n_owned);
    for (std::size_t i = 0; i < P.n_owned; ++i) total[i] = P.mass[i] * sim.gravity();
    std::size_t walls = 0, through_faces = 0;
    double scale = 0.0;
    for (const ContactRecord& c : sim.contacts()) {
      total[c.i] += c.force;
      scale = std::max(scale, norm(c.force));
      if (c.id_j < 0) {
        ++walls;
      } else if (c.j < P.n_owned) {
        total[c.j] -= c.force;  // a direct pair is listed once; a pair through a face by both owners
      } else {
        ++through_faces;
      }
    }
    ASSERT_GT(walls, 20u);
    ASSERT_GT(through_faces, 20u);
    ASSERT_GT(scale, 0.0);
    double worst = 0.0;
    for (std::size_t i = 0; i < P.n_owned; ++i) worst = std::max(worst, norm(total[i] - P.force[i]));
    EXPECT_LT(worst, 1e-12 * scale) << threads << " threads";
  }
}

TEST(ContactRecords, APairThroughAPeriodicFaceIsOneContact) {
  System sys;
  EngineOptions opt;
  sys.model = test_support::glass_model(0.9, 0.4);
  const double r = 1e-3, L = 0.01;
  sys.domain.periodic = {true, true, true};
  sys.domain.lo = {0, 0, 0};
  sys.domain.hi = {L, L, L};
  // 0 and 1 touch through the face x = 0; 2 and 3 touch directly.
  sys.particles.add(0, 0, r, sphere_mass(2520.0, r), {0.5 * r, 0.5 * L, 0.5 * L});
  sys.particles.add(1, 0, r, sphere_mass(2520.0, r), {L - 1.4 * r, 0.5 * L, 0.5 * L});
  sys.particles.add(2, 0, r, sphere_mass(2520.0, r), {0.5 * L, 0.2 * L, 0.5 * L});
  sys.particles.add(3, 0, r, sphere_mass(2520.0, r), {0.5 * L + 1.9 * r, 0.2 * L, 0.5 * L});
  opt.dt = 1e-6;
  opt.threads = 1;
  opt.warn = [](const std::string&) {};
  Simulation sim(std::move(sys), opt);
  sim.setup();
  EXPECT_EQ(sim.contacts().size(), 3u);  // the face pair from both owners, the direct pair once
  EXPECT_EQ(sim.contact_count(), 2u);
}
