#pragma once
// Small systems shared by the validation tests.
#include <cmath>
#include <cstdint>
#include <random>

#include "demix/contact/presets.hpp"
#include "demix/engine/simulation.hpp"

namespace demix::test_support {

/// glass-soft with the restitution and friction replaced (e = 1, mu = 0: conservative).
inline ContactModel glass_model(double restitution, double friction, double softening = 751.0) {
  ContactModel m;
  Material g = glass(softening);
  g.restitution = restitution;
  g.friction = friction;
  m.materials.push_back(g);
  m.species.push_back({"2mm", 0, 2e-3, 0.1});
  m.species.push_back({"3mm", 0, 3e-3, 0.1});
  m.add_wall_material(0);
  m.build();
  return m;
}

/// A 50/50-by-number mixture of 2 mm and 3 mm spheres (radii ±10 %) on a jittered cubic lattice
/// filling the box [0, L)^3 with `per_side`^3 sites, random velocities of scale v and spins w.
/// Neighbouring sites hold unlike species; a spacing of at least 2.9 mm avoids initial overlaps.
inline void fill_lattice(System& sys, int per_side, double box, double v, double w, std::uint64_t seed,
                         bool periodic = true) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a = box / per_side;
  std::int64_t id = 0;
  for (int i = 0; i < per_side; ++i) {
    for (int j = 0; j < per_side; ++j) {
      for (int k = 0; k < per_side; ++k) {
        const int s = static_cast<int>((i + j + k) % 2);
        const double r = sys.model.species[static_cast<std::size_t>(s)].mean_radius() * (1.0 + 0.1 * u(rng));
        const double m = sphere_mass(2520.0, r);
        const Vec3 x{(i + 0.5) * a + 0.02 * a * u(rng), (j + 0.5) * a + 0.02 * a * u(rng),
                     (k + 0.5) * a + 0.02 * a * u(rng)};
        sys.particles.add(id++, s, r, m, x, {v * u(rng), v * u(rng), v * u(rng)}, {w * u(rng), w * u(rng), w * u(rng)});
      }
    }
  }
  if (periodic) {
    sys.domain.periodic = {true, true, true};
    sys.domain.lo = {0, 0, 0};
    sys.domain.hi = {box, box, box};
  }
}

inline double total_energy(const Simulation& s) {
  return s.kinetic_energy() + s.rotational_energy() + s.elastic_energy() + s.gravitational_energy();
}

}  // namespace demix::test_support
