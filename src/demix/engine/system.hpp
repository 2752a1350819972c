#pragma once
// What a user (or a scenario builder) gives the engine: the system description and the engine's
// options. A Simulation takes both by value (Simulation(System, EngineOptions)), validates them
// once (setup() or resume()) and keeps them private: during a run only the engine's own working
// state changes (particle rows, wall pose under prescribed motion, lists), and the few
// legitimate changes from outside are named methods of Simulation.
#include <functional>
#include <string>
#include <vector>

#include "demix/boundary/motion.hpp"
#include "demix/boundary/periodic.hpp"
#include "demix/boundary/walls.hpp"
#include "demix/contact/contact_model.hpp"
#include "demix/core/particles.hpp"
#include "demix/core/vec3.hpp"

namespace demix {

/// The physical system at the start of a run: what a scenario builder produces.
struct System {
  /// The particles (owned rows only, no ghosts): ids, species, radii (m), masses (kg), positions
  /// (m), velocities (m/s), spins (rad/s) and motion groups (kFreeParticle or an index into
  /// `motions`).
  Particles particles;
  ContactModel model;           ///< materials, species and pair parameters; must be built (ContactModel::build)
  Walls walls;                  ///< planes and cylinders at their initial pose (m), with material and motion index
  std::vector<Motion> motions;  ///< prescribed motions of particle groups and walls (SI units)
  Domain domain;                ///< box (m), periodic directions, optional sector
  Vec3 gravity;                 ///< m/s²
};

enum class Integrator { velocity_verlet, rk4 };

/// How the engine integrates and what it checks: fixed for a run (validated by setup()/resume()).
struct EngineOptions {
  double dt = 1e-5;  ///< s
  Integrator integrator = Integrator::velocity_verlet;
  double skin = 0.0;                   ///< m; 0 = 0.1 × the largest diameter
  int threads = 0;                     ///< 0 = OpenMP's default
  int sort_every = 1;                  ///< reorder particles in space every this many rebuilds (0: never)
  double expected_impact_speed = 0.5;  ///< m/s, for the time-step check
  double warn_steps_per_contact = 20;  ///< fewer steps per shortest contact: warning (0: no check)
  double min_steps_per_contact = 8;    ///< fewer: refused (InputError), unless 0
  /// A force evaluation with an overlap above this fraction of the smaller radius of its pair
  /// stops the step with SimulationError naming the pair (0: no limit). Every step also checks
  /// that positions, velocities, spins, forces and torques are finite, and stops naming the
  /// particle and the quantity when one is not.
  double max_overlap_fraction = 0.5;
  /// Time the phases of each velocity-Verlet step per thread (Simulation::step_profile()); timing
  /// only, no effect on the results.
  bool profile = false;
  /// Receives warnings (empty: stderr). Simulation::set_warning_sink() replaces it during a run.
  std::function<void(const std::string&)> warn;
};

}  // namespace demix
