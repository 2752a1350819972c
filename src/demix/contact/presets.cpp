#include "demix/contact/presets.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <cmath>

#include "demix/core/error.hpp"

namespace demix {

Material glass(double softening) {
  Material m;
  m.name = softening == 1.0 ? "glass" : fmt::format("glass/{:g}", softening);
  m.density = 2520.0;
  m.youngs_modulus = 76.0e9 / softening;
  m.poisson_ratio = 0.22;
  m.restitution = 0.9;
  m.friction = 0.4;
  return m;
}

std::vector<std::string> preset_names() { return {"glass-hard", "glass-soft", "thesis-hard", "thesis-soft"}; }

namespace {

constexpr double kSoftening = 751.0;  // Table 3.2: stiffness divided by ≈ 751

struct TableRow {
  double d_a, d_b, kn, kt, eta_n, eta_t, mu;
};

// Table 3.1 — glass, hard (dt = 1e-6 s).
constexpr TableRow kTable31[] = {
    {2e-3, 2e-3, 1.18e9, 1.56e9, 7.83, 8.99, 0.4},
    {3e-3, 3e-3, 1.45e9, 1.91e9, 15.93, 18.27, 0.4},
    {2e-3, 3e-3, 1.30e9, 1.71e9, 10.19, 11.68, 0.4},
};
// Table 3.2 — "softened" glass (dt = 1e-5 s).
constexpr TableRow kTable32[] = {
    {2e-3, 2e-3, 1.57e6, 2.06e6, 2.85e-1, 3.26e-1, 0.4},
    {3e-3, 3e-3, 1.92e6, 2.52e6, 5.79e-1, 6.64e-1, 0.4},
    {2e-3, 3e-3, 1.72e6, 2.26e6, 3.70e-1, 4.24e-1, 0.4},
};

}  // namespace

int find_species_by_diameter(const ContactModel& model, double d) {
  for (int s = 0; s < model.n_species(); ++s) {
    const double ds = model.species[static_cast<std::size_t>(s)].diameter;
    if (std::fabs(ds - d) <= 1e-9 * ds) return s;
  }
  return -1;
}

Preset make_preset(const std::string& name, bool clamp_normal, bool per_contact) {
  const bool hard = name == "glass-hard" || name == "thesis-hard";
  const bool soft = name == "glass-soft" || name == "thesis-soft";
  if (!hard && !soft) {
    throw InputError(fmt::format("unknown preset '{}'; allowed: {}", name, fmt::join(preset_names(), ", ")));
  }
  Preset p;
  p.name = name;
  p.time_step = hard ? 1e-6 : 1e-5;
  ContactModel& m = p.model;
  m.law = ContactLaw::hertz_mindlin_tsuji;
  m.clamp_normal = clamp_normal;
  m.per_contact_radii = per_contact;
  m.materials.push_back(glass(hard ? 1.0 : kSoftening));
  m.species.push_back({"2mm", 0, 2e-3, 0.1});
  m.species.push_back({"3mm", 0, 3e-3, 0.1});
  p.wall_material = 0;
  m.add_wall_material(0);
  if (name.starts_with("thesis")) {
    for (const TableRow& row : (hard ? kTable31 : kTable32)) {
      m.overrides.push_back({find_species_by_diameter(m, row.d_a), find_species_by_diameter(m, row.d_b), row.kn, row.kt,
                             row.eta_n, row.eta_t, row.mu});
    }
    p.description = hard ? "Table 3.1 verbatim (hard glass)" : "Table 3.2 verbatim (softened glass)";
  } else {
    p.description = hard ? "glass from material properties, E = 76 GPa, e = 0.9, mu = 0.4"
                         : "glass from material properties, E = 76 GPa / 751, e = 0.9, mu = 0.4";
  }
  m.build();
  return p;
}

}  // namespace demix
