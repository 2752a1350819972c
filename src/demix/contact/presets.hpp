#pragma once
// Named contact presets. All hold the dissertation's two species, 2 mm and 3 mm glass spheres
// with ±10 % polydispersity in radius, and the glass material for walls.
//   glass-hard   E = 76 GPa, from material with e = 0.9, μ = 0.4 (η from the solved α(e))
//   glass-soft   E = 76 GPa / 751 ("softened glass"), otherwise as glass-hard
//   thesis-hard  Table 3.1 verbatim (k_n, k_t, η_n, η_t, μ)
//   thesis-soft  Table 3.2 verbatim
#include <string>
#include <vector>

#include "demix/contact/contact_model.hpp"

namespace demix {

struct Preset {
  std::string name;
  ContactModel model;     ///< built (tables filled)
  int wall_material = 0;  ///< material of walls and rough layers
  double time_step = 0;   ///< the dissertation's time step for this stiffness, s
  std::string description;
};

/// Names of all presets, in the order they are documented.
std::vector<std::string> preset_names();

/// Builds a preset. Throws InputError naming the allowed presets when `name` is unknown.
Preset make_preset(const std::string& name, bool clamp_normal = false, bool per_contact = false);

/// Glass as in SPEC §1.4, with Young's modulus divided by `softening`.
Material glass(double softening = 1.0);

/// Index of the species whose mean diameter equals d within 1e-9 relative, or -1.
int find_species_by_diameter(const ContactModel& model, double d);

}  // namespace demix
