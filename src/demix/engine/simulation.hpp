#pragma once
// The time-step loop: ghosts → neighbour list → contact forces (pairs and walls) → integration.
//
// A Simulation is built from a system description and the engine's options
// (Simulation(System, EngineOptions), engine/system.hpp), which setup() (or resume()) validates
// once. From then on the description is private and read-only from outside: the engine owns the
// particle layout (owned rows, ghost rows after them, spatial reorders at rebuilds), the walls'
// current pose (prescribed motion moves them), the neighbour and wall lists, ghost links,
// tangential springs aligned with the lists and per-thread spill lists. What may change during a
// run from outside is a short list of named methods (see "Changes during a run" below).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "demix/boundary/wall_list.hpp"
#include "demix/engine/contact_history.hpp"
#include "demix/engine/rebuild_check.hpp"
#include "demix/engine/step_profile.hpp"
#include "demix/engine/system.hpp"
#include "demix/engine/thread_ranges.hpp"
#include "demix/neighbor/verlet_list.hpp"

namespace demix {

/// Everything beyond the particle arrays (which include forces and torques) and the system
/// description that a run needs to continue bit for bit: the checkpoint's engine part.
struct EngineState {
  double time = 0.0;
  std::int64_t step = 0, rebuilds = 0;
  std::vector<Vec3> x_at_build;            ///< owned positions when the list was built
  std::vector<std::uint64_t> spring_keys;  ///< (id_i << 32 | id_j) of each list entry
  std::vector<Vec3> springs;               ///< tangential spring of each list entry
  std::vector<Vec3> wall_springs;          ///< n_owned × walls
  WallPose walls;                          ///< the walls' pose (prescribed motion moves them)
};

/// One contact as seen from particle i (for diagnostics, analysis and tests).
struct ContactRecord {
  std::int64_t id_i, id_j;  ///< j = -1 - wall index for wall contacts
  std::size_t i, j;         ///< local indices (j may be a ghost; for walls j = i)
  double overlap;
  Vec3 normal;  ///< from i to j
  Vec3 force;   ///< on i from j
  Vec3 point;   ///< contact point (midway through the overlap)
  Vec3 branch;  ///< x_j − x_i (for walls: from the centre to the contact point)
  Vec3 spring;  ///< tangential spring δ_t
};

class Simulation {
 public:
  /// An empty engine (no particles, unbuilt model): a place to move a built Simulation into.
  Simulation() = default;
  /// Takes the system description and the options; nothing is checked yet (setup() or resume()
  /// does, once).
  Simulation(System system, EngineOptions options);

  /// Validates the description and the options (the only validation: nothing can change them
  /// afterwards), builds ghosts and the neighbour list and computes the initial forces. Called
  /// by the first step() if not before.
  void setup();
  /// Instead of setup(): continue from a saved state. `saved` (owned rows in the saved order,
  /// with their forces and torques) replaces the particles given to the constructor; the rest of
  /// the description and the options must be those of the run that saved it. Validates as
  /// setup() does.
  void resume(Particles saved, const EngineState& state);
  /// The engine part of a checkpoint (call between steps).
  EngineState export_state() const;
  void step();
  void run(std::int64_t steps);

  // ---- the description (read-only) ----
  /// The engine's particle arrays: owned rows [0, n_owned), then (after setup) the ghost rows.
  /// Owned rows are reordered in space at rebuilds (sort_every); ids identify particles.
  const Particles& particles() const { return particles_; }
  const ContactModel& model() const { return model_; }
  /// The walls at their current pose (prescribed motion moves them).
  const Walls& walls() const { return walls_; }
  const std::vector<Motion>& motions() const { return motions_; }
  const Domain& domain() const { return domain_; }
  Vec3 gravity() const { return gravity_; }
  const EngineOptions& options() const { return opt_; }
  double dt() const { return opt_.dt; }  ///< s
  Integrator integrator() const { return opt_.integrator; }

  // ---- changes during a run (between steps) ----
  /// Keep the force each contact was given at every force evaluation, so that contacts() reports
  /// the forces the step applied (set it for the steps whose contacts are written; costs a store
  /// per contact while set). No effect on the results.
  void record_contact_forces(bool on) { record_contact_forces_ = on; }
  bool recording_contact_forces() const { return record_contact_forces_; }
  /// Replaces EngineOptions::warn (empty: stderr).
  void set_warning_sink(std::function<void(const std::string&)> sink) { opt_.warn = std::move(sink); }
  /// Turns the per-thread phase timing on or off (EngineOptions::profile); timing only.
  void set_profile(bool on) { opt_.profile = on; }
  /// Motion k starts at time t (s; infinity: held at rest). A settling fill holds its motions
  /// until it has settled and then starts them (scenario/filling.hpp); the motion's law and the
  /// bodies it moves stay those of the description.
  void schedule_motion_start(std::size_t k, double t);
  /// Applies `edit` to the particle arrays (owned and ghost rows; it must not add or remove
  /// rows): for tests that turn particles around or inject a broken state for the health checks.
  /// The engine does nothing at once: the next step checks the lists against the positions at
  /// the last build (a moved particle triggers a rebuild when the lists may miss a contact),
  /// refreshes the ghost rows from their owners, and starts from the forces of the last force
  /// evaluation (as if the edit had happened within the step). No validation: the step's
  /// finiteness and overlap checks see what the edit did.
  void edit_particles(const std::function<void(Particles&)>& edit);

  // ---- counters and working state ----
  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  std::int64_t rebuild_count() const { return rebuilds_; }
  /// RK4 steps started again because a stage's positions left the neighbour lists' validity.
  std::int64_t stage_rebuild_count() const { return stage_rebuilds_; }
  double interaction_skin() const { return skin_; }
  int thread_count() const { return threads_; }
  const NeighborList& neighbor_list() const { return list_; }
  /// Bytes held by the particle arrays and the engine's working arrays (capacities, scratch
  /// included): the engine's own memory, without code and libraries.
  std::size_t memory_bytes() const;
  /// Per-thread phase times since setup() or the last reset_profile() (with profile on).
  const StepProfile& step_profile() const { return prof_; }
  void reset_profile() { prof_.reset(threads_); }

  // ---- diagnostics (owned particles) ----
  double kinetic_energy() const;        ///< translational, free particles, J
  double rotational_energy() const;     ///< J
  double gravitational_energy() const;  ///< −Σ m g·x over free particles, J
  double elastic_energy() const;        ///< stored in normal and tangential springs, J
  Vec3 momentum() const;
  /// Particle–particle + particle–wall contacts, each physical contact once (a pair through a
  /// periodic image is listed by both owners).
  std::size_t contact_count() const;
  double max_overlap() const;  ///< largest overlap over all contacts, m
  /// Every contact from the view of each owned particle that lists it: a pair through a periodic
  /// image appears twice, once from each owner. The forces are those the last step applied when
  /// record_contact_forces(true) was set for it (velocity Verlet), else the contact law evaluated on the
  /// current state.
  std::vector<ContactRecord> contacts() const;
  /// Tangential spring stored for the directed pair (id_a, id_b) from a's view; 0 if none.
  Vec3 spring_between(std::int64_t id_a, std::int64_t id_b) const;
  /// Local index of the owned particle with global id `id`, or -1.
  long local_index(std::int64_t id) const;
  /// Steps per shortest contact at impact speed v: the shortest the size distribution can produce
  /// (smallest radii of every species pair and wall, contact/time_step.hpp).
  double steps_per_shortest_contact(double v) const;
  /// Throws SimulationError naming the first owned particle with a non-finite position,
  /// velocity, angular velocity, force or torque, or a non-finite tangential spring (before a
  /// checkpoint is written, so that none holds a non-finite value).
  void check_finite() const;

 private:
  // The step, in the order it runs (files: integrate_verlet.cpp, integrate_rk4.cpp,
  // force_region.cpp, rebuild.cpp, prescribed_motion.cpp).
  void step_velocity_verlet();
  template <bool kProfile>
  DisplacementBounds verlet_drift(double& probe);  ///< half kick, drift, prescribed motion
  void step_rk4();
  /// One RK4 step; false (state back at the step's start, lists rebuilt) when a stage's
  /// positions left the lists' validity.
  bool rk4_attempt();
  void restore_step_start();  ///< particles, springs and walls as saved at the start of the step
  /// Forces and torques on the owned particles with the spring policy (engine/spring_policy.hpp).
  /// Optionally first refreshes the ghost copies and last applies a kick v += kick F/m,
  /// ω += kick M/J to the free particles (velocity Verlet's second half kick), all in one
  /// parallel region.
  template <class Springs>
  void compute_forces(Springs pair_springs, Springs wall_springs, bool refresh_ghosts = false, double kick = 0.0);
  template <class Law, class Springs, bool kProfile>
  void force_region(Springs pair_springs, Springs wall_springs, bool refresh_ghosts, double kick);
  /// Prescribed motion of particle i from `start` at time t over h.
  void move_one(std::size_t i, double t, double h, const Vec3& start);
  void move_prescribed(double t, double h, const std::vector<Vec3>* from);
  void move_walls(double t, double h);  ///< from the pose saved at the step's start
  void save_wall_pose();
  bool needs_rebuild() const;
  /// Whether the lists may miss a contact, given the displacements' bounds (rebuild_check.hpp).
  bool lists_expired(const DisplacementBounds& moved) const;
  void rebuild();
  void wrap_into_primary_cell(bool have_list);
  void refresh_ghost_copies();  ///< refresh_ghosts on the engine's threads
  /// Ghost g takes its owner's position, velocity and spin through its image transform.
  void refresh_ghost(std::size_t g) {
    Particles& P = particles_;
    const GhostLink& l = ghosts_[g];
    const std::size_t copy = P.n_owned + g;
    P.pos[copy] = l.transform.point(P.pos[l.owner]);
    P.vel[copy] = l.transform.vector(P.vel[l.owner]);
    P.omega[copy] = l.transform.vector(P.omega[l.owner]);
  }

  // Set-up and checks (simulation.cpp)
  void check_time_step();
  void prepare();
  PairParams params(std::size_t i, std::size_t j) const;
  WallForceInputs wall_inputs(Vec3* applied) const;
  double overlap_limit() const;
  /// What is non-finite about the first particle with a non-finite state ("" if none).
  std::string non_finite_report(bool with_springs) const;
  [[noreturn]] void stop_non_finite(const char* where) const;
  [[noreturn]] void stop_deep_overlap() const;
  void note_team();
  void say(const std::string& message) const;  ///< to the warning sink, or stderr

  // The description (immutable from outside once set up) and the engine's own copy of what moves:
  // particles_ becomes the working arrays (ghost rows, reorders), walls_ the current pose.
  Particles particles_;
  ContactModel model_;
  Walls walls_;
  std::vector<Motion> motions_;
  Domain domain_;
  Vec3 gravity_;
  EngineOptions opt_;
  bool record_contact_forces_ = false;

  // Counters (the checkpoint's) and the step's geometry.
  double time_ = 0.0;
  std::int64_t step_ = 0;
  std::int64_t rebuilds_ = 0;
  std::int64_t stage_rebuilds_ = 0;
  std::int64_t force_evaluations_ = 0;
  std::int64_t step_in_progress_ = 0;  ///< the step being computed (step_ + 1 inside step()), for messages
  double force_time_ = 0.0;            ///< time of the force evaluation (wall velocities)
  double skin_ = 0.0;
  double cutoff_ = 0.0;
  int threads_ = 1;
  bool ready_ = false;

  // Lists and contact history, rebuilt together (rebuild.cpp).
  NeighborList list_;
  std::vector<GhostLink> ghosts_;
  detail::ContactHistory history_;  ///< pair springs, aligned with list_
  WallList wall_list_;              ///< wall entries and their springs
  std::vector<Vec3> x_at_build_;
  std::vector<std::size_t> order_;        ///< the last spatial reorder
  std::vector<std::uint32_t> old_index_;  ///< each particle's index before the last rebuild
  detail::ThreadRanges ranges_;
  /// Table pair parameters indexed by (species + n_species × prescribed) of i and of j.
  std::vector<PairParams> pair_table_;
  std::vector<int> wall_slot_;  ///< material slot of each wall

  /// The state an RK4 step starts from and its stage sums (integrate_rk4.cpp).
  struct Rk4Work {
    struct StageArrays {
      std::vector<Vec3> slope, rate, sum;  ///< previous stage's rate, this stage's rate, weighted sum
    };
    std::vector<Vec3> x0, v0, w0, sum_x, sum_v, sum_w, spring0, wall_spring0;
    StageArrays pairs, walls;
    std::size_t memory_bytes() const;
  } rk4_;
  /// The walls' pose at the start of the step (prescribed motion moves them from it).
  WallPose wall_start_;

  // Profile and health of the step.
  StepProfile prof_;
  std::vector<double> phase_end_;  ///< per thread: when it finished its part of the region
  /// Per range, the deepest overlap beyond the limit. (Non-finite forces need no probe of their
  /// own: the kick carries them into the velocities, and the next drift's or stage's probe of the
  /// positions, velocities and spins names the particle.)
  std::vector<DeepContact> deep_;
  /// Forces applied to each list entry and wall entry at force evaluation applied_at_.
  std::vector<Vec3> applied_pair_, applied_wall_;
  std::int64_t applied_at_ = -1;
};

}  // namespace demix
