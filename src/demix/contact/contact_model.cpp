#include "demix/contact/contact_model.hpp"

#include <fmt/format.h>
#include <cmath>

#include "demix/contact/restitution.hpp"
#include "demix/core/error.hpp"

namespace demix {

double effective_youngs(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

double effective_shear(const Material& a, const Material& b) {
  auto term = [](const Material& m) {
    return 2.0 * (1.0 + m.poisson_ratio) * (2.0 - m.poisson_ratio) / m.youngs_modulus;
  };
  return 1.0 / (term(a) + term(b));
}

PairParams PairEntry::at_mass(double m) const {
  return {kn, kt, alpha_n * std::sqrt(m * kn), alpha_t * std::sqrt(m * kt), mu};
}

PairParams PairEntry::at(double r, double m) const {
  const double scale = std::sqrt(r / r_eff);
  const double kn_c = kn * scale, kt_c = kt * scale;
  return {kn_c, kt_c, alpha_n * std::sqrt(m * kn_c), alpha_t * std::sqrt(m * kt_c), mu};
}

namespace {

void validate_material(const Material& m) {
  auto bad = [&](const char* what, double v, const char* allowed) {
    throw InputError(fmt::format("material '{}': {} = {} is invalid; allowed: {}", m.name, what, v, allowed));
  };
  if (!(m.density > 0)) bad("density", m.density, "> 0 kg/m^3");
  if (!(m.youngs_modulus > 0)) bad("youngs_modulus", m.youngs_modulus, "> 0 Pa");
  if (!(m.poisson_ratio > -1 && m.poisson_ratio < 0.5)) bad("poisson_ratio", m.poisson_ratio, "-1 < nu < 0.5");
  if (!(m.restitution > 0 && m.restitution <= 1)) bad("restitution", m.restitution, "0 < e <= 1");
  if (!(m.friction >= 0)) bad("friction", m.friction, ">= 0");
}

}  // namespace

PairEntry ContactModel::material_entry(int mat_a, int mat_b, double r_eff, double m_eff) const {
  const Material& a = materials.at(static_cast<std::size_t>(mat_a));
  const Material& b = materials.at(static_cast<std::size_t>(mat_b));
  PairEntry e;
  const double sr = std::sqrt(r_eff);
  e.kn = 4.0 / 3.0 * effective_youngs(a, b) * sr;  // [3.13a]
  e.kt = 8.0 * effective_shear(a, b) * sr;         // [3.13b]
  // Mixing rule for unlike materials: arithmetic means of e and mu.
  e.restitution_target = 0.5 * (a.restitution + b.restitution);
  e.mu = 0.5 * (a.friction + b.friction);
  const double alpha = solve_alpha(law, e.restitution_target, clamp_normal);  // [3.13c,d]
  e.alpha_n = alpha;
  e.alpha_t = alpha;
  e.r_eff = r_eff;
  e.m_eff = m_eff;
  return e;
}

int ContactModel::add_wall_material(int material) {
  for (std::size_t k = 0; k < wall_materials.size(); ++k) {
    if (wall_materials[k] == material) return static_cast<int>(k);
  }
  wall_materials.push_back(material);
  return static_cast<int>(wall_materials.size() - 1);
}

int ContactModel::wall_slot(int material) const {
  for (std::size_t k = 0; k < wall_materials.size(); ++k) {
    if (wall_materials[k] == material) return static_cast<int>(k);
  }
  throw InputError(fmt::format("material index {} is not registered as a wall material", material));
}

const PairEntry& ContactModel::wall_entry(int s, int wall_material) const {
  return walls_[static_cast<std::size_t>(s) * wall_materials.size() +
                static_cast<std::size_t>(wall_slot(wall_material))];
}

void ContactModel::build() {
  if (species.empty()) throw InputError("the contact model has no species");
  for (const auto& m : materials) validate_material(m);
  for (const auto& s : species) {
    if (s.material < 0 || s.material >= static_cast<int>(materials.size())) {
      throw InputError(fmt::format("species '{}' refers to material {}, which does not exist", s.name, s.material));
    }
    if (!(s.diameter > 0)) {
      throw InputError(fmt::format("species '{}': diameter {} m is invalid; allowed: > 0", s.name, s.diameter));
    }
    if (!(s.polydispersity >= 0 && s.polydispersity < 1)) {
      throw InputError(
          fmt::format("species '{}': polydispersity {} is invalid; allowed: 0 <= p < 1", s.name, s.polydispersity));
    }
  }
  const std::size_t ns = species.size();
  pairs_.assign(ns * ns, {});
  for (std::size_t a = 0; a < ns; ++a) {
    for (std::size_t b = 0; b < ns; ++b) {
      const Species& sa = species[a];
      const Species& sb = species[b];
      const double ra = sa.mean_radius(), rb = sb.mean_radius();
      const double ma = mean_mass(sa, materials), mb = mean_mass(sb, materials);
      pairs_[a * ns + b] = material_entry(sa.material, sb.material, ra * rb / (ra + rb), ma * mb / (ma + mb));
    }
  }
  for (const auto& o : overrides) {
    if (o.species_a < 0 || o.species_b < 0 || o.species_a >= n_species() || o.species_b >= n_species()) {
      throw InputError("a pair table entry names a species that does not exist");
    }
    if (!(o.kn > 0 && o.kt >= 0)) throw InputError("a pair table entry needs kn > 0 and kt >= 0");
    for (auto [a, b] : {std::pair{o.species_a, o.species_b}, std::pair{o.species_b, o.species_a}}) {
      PairEntry& e = pairs_[index(a, b)];
      e.kn = o.kn;
      e.kt = o.kt;
      if (o.eta_n) {
        e.alpha_n = *o.eta_n / std::sqrt(e.m_eff * o.kn);
        e.restitution_target = 0.0;
      }
      if (o.eta_t) e.alpha_t = o.kt > 0 ? *o.eta_t / std::sqrt(e.m_eff * o.kt) : 0.0;
      if (o.mu) e.mu = *o.mu;
    }
  }
  walls_.assign(ns * wall_materials.size(), {});
  for (std::size_t s = 0; s < ns; ++s) {
    for (std::size_t w = 0; w < wall_materials.size(); ++w) {
      const Species& sp = species[s];
      PairEntry e = material_entry(sp.material, wall_materials[w], sp.mean_radius(), mean_mass(sp, materials));
      // An explicit table fixes the damping prefactor of like pairs; walls of the same material
      // keep that prefactor, so that tables and walls describe one material.
      const PairEntry& like = pairs_[index(static_cast<int>(s), static_cast<int>(s))];
      if (like.restitution_target == 0.0 && sp.material == wall_materials[w]) {
        e.alpha_n = like.alpha_n;
        e.alpha_t = like.alpha_t;
        e.restitution_target = 0.0;
      }
      walls_[s * wall_materials.size() + w] = e;
    }
  }
  table_free_.assign(ns * ns, {});
  table_fixed_.assign(ns * ns, {});
  for (std::size_t a = 0; a < ns; ++a) {
    for (std::size_t b = 0; b < ns; ++b) {
      const PairEntry& e = pairs_[a * ns + b];
      table_free_[a * ns + b] = e.at_mass(e.m_eff);
      table_fixed_[a * ns + b] = e.at_mass(mean_mass(species[a], materials));
    }
  }
  table_wall_.assign(walls_.size(), {});
  for (std::size_t k = 0; k < walls_.size(); ++k) table_wall_[k] = walls_[k].at_mass(walls_[k].m_eff);
}

}  // namespace demix
