#pragma once
// Materials and species: what a particle (or a wall) is made of and how large it is.
#include <string>
#include <vector>

namespace demix {

/// Elastic and collisional properties of a material (SI units).
struct Material {
  std::string name;
  double density = 0.0;         ///< kg/m^3
  double youngs_modulus = 0.0;  ///< Pa
  double poisson_ratio = 0.0;   ///< -
  double restitution = 0.0;     ///< normal coefficient of restitution asked for, -
  double friction = 0.0;        ///< Coulomb coefficient mu, -
};

/// A species: one material, one mean diameter, and a uniform spread of the radius.
struct Species {
  std::string name;
  int material = 0;             ///< index into the material list
  double diameter = 0.0;        ///< mean diameter, m
  double polydispersity = 0.0;  ///< radii uniform in R (1 +- polydispersity), e.g. 0.1 for +-10 %

  double mean_radius() const { return 0.5 * diameter; }
};

/// Mass of a sphere of radius r and density rho.
double sphere_mass(double density, double r);

/// Mass of the species' mean-radius sphere: the mass the dissertation's tables use.
double mean_mass(const Species& s, const std::vector<Material>& materials);

}  // namespace demix
