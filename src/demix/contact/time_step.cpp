#include "demix/contact/time_step.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "demix/core/error.hpp"
#include "demix/core/particles.hpp"

namespace demix {

double contact_duration_estimate(ContactLaw law, double kn, double m_eff, double v) {
  if (law == ContactLaw::linear_spring_dashpot) return std::numbers::pi * std::sqrt(m_eff / kn);
  return 3.21 * std::pow(m_eff / kn, 0.4) * std::pow(v, -0.2);
}

namespace {

const Species& species_at(const ContactModel& m, int s) { return m.species.at(static_cast<std::size_t>(s)); }

double mass_of(const ContactModel& m, int s, double r) {
  return sphere_mass(m.materials.at(static_cast<std::size_t>(species_at(m, s).material)).density, r);
}

/// The ends of a species' radius range R (1 ± p).
std::array<double, 2> radius_range(const Species& s) {
  return {s.mean_radius() * (1.0 - s.polydispersity), s.mean_radius() * (1.0 + s.polydispersity)};
}

std::string mm(double r) { return fmt::format("{:.4g} mm", r * 1e3); }

bool has(const std::vector<char>& role, int s, bool if_unknown) {
  return role.empty() ? if_unknown : role.at(static_cast<std::size_t>(s)) != 0;
}

}  // namespace

std::string ContactCase::describe(const ContactModel& model) const {
  const std::string a = fmt::format("{} (R = {})", species_at(model, species_a).name, mm(radius_a));
  switch (partner) {
    case Partner::wall:
      return fmt::format("{} on a wall of {}", a, model.materials.at(static_cast<std::size_t>(species_b)).name);
    case Partner::prescribed:
      return fmt::format("{} on a fixed {} (R = {})", a, species_at(model, species_b).name, mm(radius_b));
    case Partner::particle:
      break;
  }
  return fmt::format("{} on {} (R = {})", a, species_at(model, species_b).name, mm(radius_b));
}

ContactCase contact_case(const ContactModel& model, ContactCase::Partner partner, int a, int b, double ra, double rb,
                         double v) {
  using P = ContactCase::Partner;
  ContactCase c;
  c.partner = partner;
  c.species_a = a;
  c.species_b = b;
  c.radius_a = ra;
  c.radius_b = partner == P::wall ? std::numeric_limits<double>::infinity() : rb;
  const double ma = mass_of(model, a, ra);
  // A wall and a prescribed particle are infinitely heavy [3.13]; a wall has infinite radius.
  c.m_eff = partner == P::particle ? ma * mass_of(model, b, rb) / (ma + mass_of(model, b, rb)) : ma;
  const double r_eff = partner == P::wall ? ra : ra * rb / (ra + rb);
  const PairEntry& e = partner == P::wall ? model.wall_entry(a, b) : model.pair_entry(a, b);
  // The stiffness Simulation::params / wall_params apply to this contact.
  c.kn = model.per_contact_radii ? e.at(r_eff, c.m_eff).kn : e.kn;
  c.duration = contact_duration_estimate(model.law, c.kn, c.m_eff, v);
  return c;
}

SpeciesRoles species_roles(const Particles& p, int n_species) {
  SpeciesRoles r;
  if (p.n_owned == 0) return r;
  r.free.assign(static_cast<std::size_t>(n_species), 0);
  r.prescribed.assign(static_cast<std::size_t>(n_species), 0);
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const auto s = static_cast<std::size_t>(p.species[i]);
    if (s >= r.free.size()) continue;  // Simulation::prepare refuses it with its own message
    (p.is_free(i) ? r.free : r.prescribed)[s] = 1;
  }
  return r;
}

ContactCase shortest_contact_case(const ContactModel& model, double v, const SpeciesRoles& roles) {
  using P = ContactCase::Partner;
  if (!(v > 0.0)) throw InputError(fmt::format("impact speed {} m/s is invalid; allowed: > 0", v));
  ContactCase best;
  auto consider = [&](const ContactCase& c) {
    if (c.duration < best.duration) best = c;
  };
  for (int a = 0; a < model.n_species(); ++a) {
    if (!has(roles.free, a, true)) continue;
    const auto ra = radius_range(species_at(model, a));
    for (int b = 0; b < model.n_species(); ++b) {
      const auto rb = radius_range(species_at(model, b));
      for (double x : ra) {
        for (double y : rb) {
          if (has(roles.free, b, true)) consider(contact_case(model, P::particle, a, b, x, y, v));
          if (has(roles.prescribed, b, false)) consider(contact_case(model, P::prescribed, a, b, x, y, v));
        }
      }
    }
    for (int w : model.wall_materials) {
      for (double x : ra) consider(contact_case(model, P::wall, a, w, x, 0.0, v));
    }
  }
  return best;
}

double shortest_contact(const ContactModel& model, double v, const SpeciesRoles& roles) {
  return shortest_contact_case(model, v, roles).duration;
}

std::string check_time_step(const ContactModel& model, double dt, double v, double warn_steps, double min_steps,
                            const SpeciesRoles& roles) {
  if (min_steps <= 0.0 && warn_steps <= 0.0) return "";
  const ContactCase limiting = shortest_contact_case(model, v, roles);
  const double tc = limiting.duration;
  const double steps = tc / dt;
  if (min_steps > 0.0 && steps < min_steps) {
    throw InputError(fmt::format(
        "time step {:g} s resolves the shortest contact ({}: {:.3g} s at {:g} m/s impact speed) with only {:.1f} "
        "steps; at least {:g} are required: use dt <= {:.3g} s ({:g} steps: dt <= {:.3g} s), or lower the limit "
        "explicitly",
        dt, limiting.describe(model), tc, v, steps, min_steps, tc / min_steps, warn_steps,
        tc / std::max(1.0, warn_steps)));
  }
  if (warn_steps > 0.0 && steps < warn_steps) {
    return fmt::format(
        "warning: time step {:g} s resolves the shortest contact ({}: {:.3g} s at {:g} m/s) with {:.1f} steps "
        "(< {:g}); restitution errors of about 1 % are expected; dt <= {:.3g} s avoids this",
        dt, limiting.describe(model), tc, v, steps, warn_steps, tc / warn_steps);
  }
  return "";
}

}  // namespace demix
