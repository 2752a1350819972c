#pragma once
// One binary collision (sphere–sphere, or sphere–flat wall) simulated by the full engine: the
// measurement behind `demix collide`, the restitution reported by `demix params`, and several
// validation tests.
#include <optional>

#include "demix/contact/contact_model.hpp"
#include "demix/engine/simulation.hpp"

namespace demix {

struct CollisionSetup {
  int species_1 = 0;
  int species_2 = 0;       ///< ignored with wall = true
  double radius_1 = 0.0;   ///< m
  double radius_2 = 0.0;   ///< m
  double speed = 0.1;      ///< impact speed |v_rel| before contact, m/s
  double angle_deg = 0.0;  ///< angle of the relative velocity from the normal
  bool wall = false;       ///< sphere 1 against a flat wall of `wall_material`
  int wall_material = 0;
  Integrator integrator = Integrator::velocity_verlet;
  double dt = 0.0;  ///< 0: the contact time estimate / steps_per_contact
  double steps_per_contact = 200.0;
  double min_steps = 8.0;  ///< refuse dt that resolves the contact with fewer steps
};

struct CollisionResult {
  double restitution = 0.0;                      ///< −v_n,after / v_n,before (contact points, normal part)
  double contact_time = 0.0;                     ///< time with δ_n > 0, s (interpolated at entry and exit)
  double max_overlap = 0.0;                      ///< m
  std::optional<double> tangential_restitution;  ///< −v_t,after·t̂ / |v_t,before| (none if v_t = 0)
  double omega_after = 0.0;                      ///< |ω| of sphere 1 after contact, rad/s
  double tangential_velocity_change = 0.0;       ///< |Δ(v_1 tangential)| of sphere 1's centre, m/s
  double dt = 0.0;                               ///< the step used, s
  double estimated_contact_time = 0.0;           ///< 3.21 (m/k)^{2/5} v_n^{−1/5}, s
  long steps = 0;
};

/// Runs the collision with the engine. Throws InputError for an unresolvable dt or bad input.
CollisionResult simulate_collision(const ContactModel& model, const CollisionSetup& setup);

}  // namespace demix

namespace demix {

struct Preset;

/// Species index of diameter d in the preset; for material presets (glass-*) a species of that
/// diameter is added to the model (and the model rebuilt) when missing. Throws InputError.
int species_for_diameter(Preset& preset, double d);

}  // namespace demix
