#include "demix/engine/simulation.hpp"

// Set-up, validation, checkpoint export and resume, and the messages of a step that stops. The
// step itself: integrate_verlet.cpp, integrate_rk4.cpp, force_region.cpp, rebuild.cpp.
#include <fmt/format.h>
#include <omp.h>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <utility>

#include "demix/contact/laws.hpp"
#include "demix/contact/time_step.hpp"
#include "demix/core/buffers.hpp"
#include "demix/core/error.hpp"
#include "demix/engine/spring_policy.hpp"

namespace demix {

namespace {

/// "position (nan, 0, 1)" for a non-finite vector, else "".
std::string describe_if_non_finite(const char* name, const Vec3& v) {
  if (std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) return {};
  return fmt::format("{} ({}, {}, {})", name, v.x, v.y, v.z);
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Set-up and validation

Simulation::Simulation(System system, EngineOptions options)
    : particles_(std::move(system.particles)),
      model_(std::move(system.model)),
      walls_(std::move(system.walls)),
      motions_(std::move(system.motions)),
      domain_(std::move(system.domain)),
      gravity_(system.gravity),
      opt_(std::move(options)) {}

void Simulation::setup() {
  step_in_progress_ = step_;
  prepare();
  rebuild();
  force_time_ = time_;
  compute_forces(detail::VerletSprings{history_.springs(), history_.touched(), 0.0},
                 detail::VerletSprings{wall_list_.springs(), nullptr, 0.0});
  ready_ = true;
}

void Simulation::prepare() {
  Particles& p = particles_;
  if (p.size() != p.n_owned) throw InputError("setup() expects owned particles only (no ghosts)");
  if (!(opt_.dt > 0.0)) throw InputError(fmt::format("time step {} s is invalid; allowed: > 0", opt_.dt));
  if (model_.n_species() == 0 || model_.pair_entry(0, 0).kn <= 0.0) {
    throw InputError("the contact model must be built (ContactModel::build) before setup()");
  }
  if (p.n_owned >= (std::size_t{1} << 31)) throw InputError("more than 2^31 particles");
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (p.species[i] < 0 || p.species[i] >= model_.n_species()) {
      throw InputError(fmt::format("particle {} has species {}, which does not exist", p.id[i], p.species[i]));
    }
    if (!(p.radius[i] > 0.0) || !(p.mass[i] > 0.0)) {
      throw InputError(
          fmt::format("particle {} has radius {} m and mass {} kg; both must be > 0", p.id[i], p.radius[i], p.mass[i]));
    }
    if (p.motion[i] != kFreeParticle && (p.motion[i] < 0 || p.motion[i] >= static_cast<int>(motions_.size()))) {
      throw InputError(
          fmt::format("particle {} refers to motion group {}, which does not exist", p.id[i], p.motion[i]));
    }
    if (p.id[i] < 0 || p.id[i] >= (std::int64_t{1} << 31)) {
      throw InputError(fmt::format("particle id {} is out of range [0, 2^31)", p.id[i]));
    }
  }
  if (const std::string bad = non_finite_report(false); !bad.empty()) throw InputError(bad);
  if (!(opt_.max_overlap_fraction >= 0.0)) {
    throw InputError(
        fmt::format("max_overlap_fraction {} is invalid; allowed: >= 0 (0: no limit)", opt_.max_overlap_fraction));
  }
  // Pair parameters by (species, prescribed?) of both particles, for the force loop: a pair of
  // two prescribed particles is never listed (its slot holds the free-fixed entry).
  const std::size_t ns = static_cast<std::size_t>(model_.n_species());
  pair_table_.assign(4 * ns * ns, {});
  for (std::size_t a = 0; a < 2 * ns; ++a) {
    for (std::size_t b = 0; b < 2 * ns; ++b) {
      const int sa = static_cast<int>(a % ns), sb = static_cast<int>(b % ns);
      const bool fixed_a = a >= ns, fixed_b = b >= ns;
      pair_table_[a * 2 * ns + b] =
          fixed_a && !fixed_b ? model_.table_params(sb, sa, true) : model_.table_params(sa, sb, fixed_b);
    }
  }
  wall_slot_.clear();
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    wall_slot_.push_back(model_.wall_slot(walls_.material(w)));
    const int m = walls_.motion(w);
    if (m < -1 || m >= static_cast<int>(motions_.size())) {
      throw InputError(fmt::format("wall {} refers to motion {}, which does not exist", w, m));
    }
  }

  threads_ = opt_.threads > 0 ? opt_.threads : omp_get_max_threads();
  const double r_max = max_radius(p);
  skin_ = opt_.skin > 0.0 ? opt_.skin : 0.2 * r_max;
  cutoff_ = 2.0 * r_max + skin_;
  domain_.validate(cutoff_);
  if (domain_.has_sector()) {
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      const double r = std::hypot(p.pos[i].x, p.pos[i].y);
      if (r < domain_.sector_inner_radius) {
        throw InputError(
            fmt::format("particle {} is at r = {:g} m from the sector's axis, inside its inner radius "
                        "{:g} m (Domain::sector_inner_radius)",
                        p.id[i], r, domain_.sector_inner_radius));
      }
    }
  }
  check_time_step();

  const std::size_t n = p.n_owned;
  wall_list_.reset(n);
  ranges_.reset(threads_, n);
  deep_.assign(static_cast<std::size_t>(threads_), {});
  prof_.reset(threads_);
  phase_end_.assign(static_cast<std::size_t>(threads_), 0.0);
  p.reserve(2 * n + 64);
  history_.clear();
  list_ = NeighborList{};
}

EngineState Simulation::export_state() const {
  EngineState s;
  s.time = time_;
  s.step = step_;
  s.rebuilds = rebuilds_;
  s.x_at_build = x_at_build_;
  history_.export_to(list_, particles_, s.spring_keys, s.springs);
  s.wall_springs = wall_list_.dense(particles_.n_owned, walls_.size());
  s.walls = pose_of(walls_);
  return s;
}

void Simulation::resume(Particles saved, const EngineState& s) {
  if (ready_) throw InputError("resume() is for an engine that is not set up yet");
  particles_ = std::move(saved);
  Particles& P = particles_;
  const std::size_t n = P.n_owned;
  if (s.x_at_build.size() != n || s.wall_springs.size() != n * walls_.size() || !fits(s.walls, walls_)) {
    throw InputError("the saved state does not belong to this system (particle or wall counts differ)");
  }
  prepare();
  for (const std::vector<Vec3>* springs : {&s.springs, &s.wall_springs}) {
    for (const Vec3& v : *springs) {
      if (!describe_if_non_finite("spring", v).empty())
        throw InputError("the saved state holds a non-finite tangential spring");
    }
  }
  if (const std::string bad = non_finite_report(false); !bad.empty()) throw InputError(bad);
  time_ = s.time;
  step_ = s.step;
  rebuilds_ = s.rebuilds;
  set_pose(walls_, s.walls);
  // Rebuild the very list of the last build: ghosts and pairs from the positions it was built
  // from (already wrapped and ordered), then return to the current positions.
  const std::vector<Vec3> now(P.pos.begin(), P.pos.begin() + static_cast<long>(n));
  std::copy(s.x_at_build.begin(), s.x_at_build.end(), P.pos.begin());
  make_ghosts(P, domain_, cutoff_, ghosts_);
  build_neighbor_list(P, skin_, list_, threads_, domain_.periodic);
  const std::size_t nw = walls_.size();
  wall_list_.build(P, walls_, skin_, threads_,
                   [&](std::size_t i, std::size_t w) { return s.wall_springs[i * nw + w]; });
  std::size_t loaded = 0, kept = 0;
  for (const Vec3& v : s.wall_springs) loaded += v == Vec3{} ? 0 : 1;
  for (const Vec3& v : wall_list_.spring_vector()) kept += v == Vec3{} ? 0 : 1;
  if (kept != loaded)
    throw InputError("the saved wall springs do not match the rebuilt wall list (state from another system?)");
  std::copy(now.begin(), now.end(), P.pos.begin());
  refresh_ghosts(P, ghosts_);
  x_at_build_ = s.x_at_build;
  history_.import_from(list_, P, s.spring_keys, s.springs);
  ranges_.split(list_, ghosts_, n);
  ready_ = true;  // forces and torques are those saved with the particles
}

void Simulation::schedule_motion_start(std::size_t k, double t) {
  if (k >= motions_.size()) {
    throw InputError(fmt::format("motion {} does not exist ({} motions)", k, motions_.size()));
  }
  motions_[k].start_time = t;
}

void Simulation::edit_particles(const std::function<void(Particles&)>& edit) {
  const std::size_t rows = particles_.size(), owned = particles_.n_owned;
  edit(particles_);
  if (particles_.size() != rows || particles_.n_owned != owned) {
    throw std::logic_error("Simulation::edit_particles: the edit added or removed particle rows");
  }
}

double Simulation::steps_per_shortest_contact(double v) const {
  return shortest_contact(model_, v, species_roles(particles_, model_.n_species())) / opt_.dt;
}

void Simulation::check_time_step() {
  // The shortest contact the size distribution can produce (smallest radii, time_step.hpp).
  const std::string msg =
      demix::check_time_step(model_, opt_.dt, opt_.expected_impact_speed, opt_.warn_steps_per_contact,
                             opt_.min_steps_per_contact, species_roles(particles_, model_.n_species()));
  if (!msg.empty()) say(msg);
}

double Simulation::overlap_limit() const {
  return opt_.max_overlap_fraction > 0.0 ? opt_.max_overlap_fraction : std::numeric_limits<double>::infinity();
}

std::string Simulation::non_finite_report(bool with_springs) const {
  // The state first: a non-finite position spreads to its partners' forces within the step.
  const Particles& P = particles_;
  for (bool state : {true, false}) {
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      std::string what;
      auto add = [&](const char* name, const Vec3& v) {
        const std::string d = describe_if_non_finite(name, v);
        if (!d.empty()) what += (what.empty() ? "" : ", ") + d;
      };
      if (state) {
        add("position", P.pos[i]);
        add("velocity", P.vel[i]);
        add("angular velocity", P.omega[i]);
      } else {
        add("force", P.force[i]);
        add("torque", P.torque[i]);
      }
      if (!what.empty()) return fmt::format("particle {} has a non-finite {}", P.id[i], what);
    }
  }
  if (with_springs) {
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      for (std::uint32_t k = list_.first[i]; k < list_.first[i + 1]; ++k) {
        const std::string d = describe_if_non_finite("tangential spring", history_.spring(k));
        if (!d.empty())
          return fmt::format("the pair of particles {} and {} has a non-finite {}", P.id[i], P.id[list_.other[k]], d);
      }
      for (std::uint32_t e = wall_list_.begin(i); e < wall_list_.end(i); ++e) {
        const std::string d = describe_if_non_finite("wall spring", wall_list_.spring(e));
        if (!d.empty()) return fmt::format("particle {} has a non-finite {}", P.id[i], d);
      }
    }
  }
  return {};
}

void Simulation::check_finite() const {
  if (const std::string bad = non_finite_report(true); !bad.empty()) {
    throw SimulationError(fmt::format("{} at step {} (t = {:.9g} s)", bad, step_, time_));
  }
}

void Simulation::stop_non_finite(const char* where) const {
  std::string bad = non_finite_report(true);
  if (bad.empty()) bad = fmt::format("a non-finite {} appeared", where);
  throw SimulationError(fmt::format(
      "{} at step {} (t = {:.9g} s); likely causes: a time step too large for the contact stiffness, particles "
      "placed on top of each other, or a non-finite value set from outside",
      bad, step_in_progress_, time_));
}

void Simulation::stop_deep_overlap() const {
  DeepContact worst;
  for (const DeepContact& d : deep_) {
    if (d.fraction > worst.fraction) worst = d;
  }
  const std::string with = worst.id_j >= 0 ? fmt::format("particles {} and {}", worst.id_i, worst.id_j)
                                           : fmt::format("particle {} and wall {}", worst.id_i, -1 - worst.id_j);
  throw SimulationError(fmt::format(
      "the overlap of {} reached {:.3g} of the smaller radius at step {} (t = {:.9g} s; limit {:.3g}); likely "
      "causes: a time step too large for the impact speed, particles created overlapping, or a wall moved into them",
      with, worst.fraction, step_in_progress_, time_, opt_.max_overlap_fraction));
}

void Simulation::say(const std::string& message) const {
  if (opt_.warn) {
    opt_.warn(message);
  } else {
    std::cerr << message << '\n';
  }
}

void Simulation::note_team() {
  if (const auto warning = ranges_.short_team_warning()) say(*warning);
}

// ------------------------------------------------------------------------------------------------
// Contact parameters

PairParams Simulation::params(std::size_t i, std::size_t j) const {
  const Particles& p = particles_;
  if (!model_.per_contact_radii) {
    if (p.is_free(i)) return model_.table_params(p.species[i], p.species[j], !p.is_free(j));
    return model_.table_params(p.species[j], p.species[i], true);
  }
  const double r = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
  const double m = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
  return model_.pair_entry(p.species[i], p.species[j]).at(r, m);
}

// ------------------------------------------------------------------------------------------------
// Stepping

void Simulation::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

void Simulation::step() {
  if (!ready_) setup();
  step_in_progress_ = step_ + 1;
  save_wall_pose();
  if (opt_.integrator == Integrator::velocity_verlet) {
    step_velocity_verlet();
  } else {
    step_rk4();
  }
}

std::size_t Simulation::memory_bytes() const {
  const Particles& P = particles_;
  std::size_t b = held(P.id) + held(P.species) + held(P.motion) + held(P.radius) + held(P.mass) + held(P.inv_mass) +
                  held(P.inv_inertia) + held(P.pos) + held(P.vel) + held(P.omega) + held(P.force) + held(P.torque) +
                  held(P.scratch.i64) + held(P.scratch.i32) + held(P.scratch.f64) + held(P.scratch.v3);
  const NeighborList::Scratch& L = list_.scratch;
  b += held(list_.first) + held(list_.other) + held(L.cell_of) + held(L.cell_start) + held(L.sorted) + held(L.hist) +
       held(L.block) + held(L.px) + held(L.py) + held(L.pz) + held(L.pr);
  for (const auto& seg : L.segment) b += held(seg);
  b += held(ghosts_) + history_.memory_bytes() + wall_list_.memory_bytes() + held(pair_table_) + held(wall_slot_) +
       held(x_at_build_) + held(old_index_) + held(order_) + ranges_.memory_bytes() + rk4_.memory_bytes();
  return b;
}

}  // namespace demix
