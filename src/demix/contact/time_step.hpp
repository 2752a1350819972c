#pragma once
// How well a time step resolves the contacts of a contact model.
//
// The shortest contact is the shortest one the size distribution can produce, not the one of the
// mean particles: every species pair, every species against a prescribed particle (glued beads,
// rough wall spheres: infinitely heavy) and against every wall material, with each radius at
// either end of its polydispersity range R (1 ± p), masses m = 4/3 π ρ R³ of those radii, and
// the normal stiffness the engine applies to that contact:
//   table mode (the default, as the dissertation): k_n of the species pair's table entry, fixed
//     (taken at the mean radii, also for the published Tables 3.1 and 3.2), while the dynamics
//     uses each particle's own mass, so m_eff = m_1 m_2 / (m_1 + m_2) of the actual radii;
//   per-contact mode: k_n · sqrt(R_eff / R_eff,table) with R_eff of the actual radii.
// In table mode t_c grows with either radius (m_eff does). In per-contact mode
// m_eff/k_n ∝ m_eff / sqrt(R_eff) grows with a radius while the two are comparable and falls
// once it exceeds the other by about 2.4× (m_eff saturates at the lighter mass, R_eff not yet);
// either way it has no interior minimum in either radius, so the shortest contact lies at a
// corner of the range, and every corner is evaluated. With ±10 % polydispersity in table mode the
// shortest like-pair contact is 0.9^{6/5} = 0.881 of the mean pair's.
#include <limits>
#include <string>
#include <vector>

#include "demix/contact/contact_model.hpp"

namespace demix {

struct Particles;

/// Duration of an undamped normal collision at impact speed v:
///   Hertz  t_c = 3.21 (m_eff/k_n)^{2/5} v^{−1/5}   (SPEC §1.5)
///   linear t_c = π sqrt(m_eff/k_n)
double contact_duration_estimate(ContactLaw law, double kn, double m_eff, double v);

/// One contact the size distribution can produce.
struct ContactCase {
  enum class Partner { particle, prescribed, wall };
  Partner partner = Partner::particle;
  int species_a = 0;      ///< the free particle
  int species_b = 0;      ///< its partner's species (particle or prescribed), or the wall material
  double radius_a = 0.0;  ///< m
  double radius_b = 0.0;  ///< m (infinite for a wall)
  double kn = 0.0;        ///< normal stiffness the engine applies, N/m^{3/2} (Hertz) or N/m
  double m_eff = 0.0;     ///< kg (m_a against an infinitely heavy partner)
  double duration = std::numeric_limits<double>::infinity();  ///< contact_duration_estimate, s

  /// E.g. "2mm (R = 0.9 mm) on 2mm (R = 0.9 mm)", "2mm (R = 0.9 mm) on the wall of glass".
  std::string describe(const ContactModel& model) const;
};

/// Which species occur as free particles and which as prescribed ones. Empty vectors: every
/// species free, none prescribed (a model on its own).
struct SpeciesRoles {
  std::vector<char> free, prescribed;
};

/// The roles of the species in a particle set (owned particles); all free when it is empty.
SpeciesRoles species_roles(const Particles& particles, int n_species);

/// The shortest contact at impact speed v over every pair the size distribution can produce
/// (see above). Throws InputError for v <= 0.
ContactCase shortest_contact_case(const ContactModel& model, double v, const SpeciesRoles& roles = {});

/// Its duration, s.
double shortest_contact(const ContactModel& model, double v, const SpeciesRoles& roles = {});

/// The rule of SPEC §1.5 at time step dt and impact speed v: throws InputError when the shortest
/// contact gets fewer than min_steps (0: never), returns a warning when it gets fewer than
/// warn_steps (0: never), "" otherwise. Both messages name the limiting contact and the dt needed.
std::string check_time_step(const ContactModel& model, double dt, double v, double warn_steps, double min_steps,
                            const SpeciesRoles& roles = {});

/// Duration of one given contact: species a at radius ra (free) against species b at radius rb
/// (free, or prescribed), or against the wall material b (ra only). Uses the stiffness the engine
/// applies (table or per-contact).
ContactCase contact_case(const ContactModel& model, ContactCase::Partner partner, int a, int b, double ra, double rb,
                         double v);

}  // namespace demix
