#include "demix/core/material.hpp"

#include <numbers>

namespace demix {

double sphere_mass(double density, double r) { return density * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

double mean_mass(const Species& s, const std::vector<Material>& materials) {
  return sphere_mass(materials.at(static_cast<std::size_t>(s.material)).density, s.mean_radius());
}

}  // namespace demix
