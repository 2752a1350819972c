#pragma once
// Pair parameters of every species pair and every species–wall-material pair.
//
// From material properties [3.13]:
//   1/R_eff = 1/R_1 + 1/R_2,   1/m_eff = 1/m_1 + 1/m_2   (a wall or a prescribed particle has
//   infinite mass; a wall infinite radius),
//   1/E_eff = (1−ν_1²)/E_1 + (1−ν_2²)/E_2,   1/G_eff = 2(1+ν_1)(2−ν_1)/E_1 + 2(1+ν_2)(2−ν_2)/E_2,
//   k_n = 4/3 E_eff sqrt(R_eff),  k_t = 8 G_eff sqrt(R_eff),
//   η_n = α(e) sqrt(m_eff k_n),   η_t = α(e) sqrt(m_eff k_t),
// with α(e) from the collision ODE (restitution.hpp). A table entry keeps (k_n, k_t, α_n, α_t, μ)
// at the species' mean radii and masses, as the dissertation does; explicit tables (Tables 3.1,
// 3.2) are stored the same way, with α = η/sqrt(m_eff k) implied by the table. Per-contact mode
// rescales k by sqrt(R_eff/R_eff,mean) and recomputes η from the contact's actual masses.
#include <optional>
#include <string>
#include <vector>

#include "demix/contact/laws.hpp"
#include "demix/core/material.hpp"

namespace demix {

/// Coefficients of one species pair at the mean radii, with the damping as prefactors alpha.
struct PairEntry {
  double kn = 0, kt = 0;            ///< stiffness at r_eff
  double alpha_n = 0, alpha_t = 0;  ///< η = α sqrt(m_eff k)
  double mu = 0;
  double r_eff = 0;               ///< effective radius the stiffness refers to, m
  double m_eff = 0;               ///< effective mass of two free mean particles, kg
  double restitution_target = 0;  ///< e the entry was built for (0 if from an explicit table)

  /// Parameters of a contact with effective mass m_eff (stiffness at the table radius).
  PairParams at_mass(double m) const;
  /// Parameters of a contact with effective radius r and mass m (per-contact evaluation).
  PairParams at(double r, double m) const;
};

/// An explicit pair entry (from a published table) that replaces the material-derived one.
struct PairOverride {
  int species_a = 0, species_b = 0;
  double kn = 0, kt = 0;
  std::optional<double> eta_n, eta_t;  ///< absent: η from α(e) of the materials' restitution
  std::optional<double> mu;
};

class ContactModel {
 public:
  ContactLaw law = ContactLaw::hertz_mindlin_tsuji;
  bool clamp_normal = false;       ///< never attractive normal force (SPEC §1.3 option)
  bool per_contact_radii = false;  ///< evaluate k and η from each contact's actual radii/masses
  std::vector<Material> materials;
  std::vector<Species> species;
  std::vector<PairOverride> overrides;
  std::vector<int> wall_materials;  ///< materials walls may use (filled by add_wall_material)

  /// Computes every table; call after materials/species/overrides are set. Throws InputError.
  void build();

  int n_species() const { return static_cast<int>(species.size()); }
  const PairEntry& pair_entry(int a, int b) const { return pairs_[index(a, b)]; }
  const PairEntry& wall_entry(int s, int wall_material) const;

  /// Parameters for particles a, b at the table radii: both free, or b prescribed (infinitely heavy).
  const PairParams& table_params(int a, int b, bool b_prescribed) const {
    return b_prescribed ? table_fixed_[index(a, b)] : table_free_[index(a, b)];
  }
  const PairParams& table_wall_params(int s, int wall_slot) const {
    return table_wall_[static_cast<std::size_t>(s) * wall_materials.size() + wall_slot];
  }
  /// Slot of a material in wall_materials (added if new); call before build().
  int add_wall_material(int material);
  int wall_slot(int material) const;

 private:
  std::size_t index(int a, int b) const {
    return static_cast<std::size_t>(a) * species.size() + static_cast<std::size_t>(b);
  }
  PairEntry material_entry(int mat_a, int mat_b, double r_eff, double m_eff) const;

  std::vector<PairEntry> pairs_;  // n_species²
  std::vector<PairEntry> walls_;  // n_species × n_wall_materials
  std::vector<PairParams> table_free_, table_fixed_, table_wall_;
};

/// Effective moduli of [3.13] for two materials.
double effective_youngs(const Material& a, const Material& b);
double effective_shear(const Material& a, const Material& b);

}  // namespace demix
