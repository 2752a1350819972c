#pragma once
// The vertical chute of the dissertation [§2.4; ch. 5–6]: a box periodic in x (D) and z (L, the
// flow direction, gravity along −z), bounded by flat walls at y = ±W/2 that are roughened by a
// layer of fixed 2 mm spheres with centres 1–2 mm from the wall (random close packed in x–z).
// The flowing mixture fills the free slab between the rough layers at a given solids fraction
// ⟨f⟩, placed randomly without overlap and released with small random velocities.
#include <cstdint>
#include <vector>

#include "demix/engine/simulation.hpp"

namespace demix {

struct ChuteSpec {
  double depth_x = 0.040;    ///< D, periodic, m
  double width_y = 0.050;    ///< W, wall to wall, m
  double length_z = 0.050;   ///< L, periodic (flow direction), m
  double solids_fraction = 0.60;  ///< ⟨f⟩ of the flowing particles in the free slab
  long particle_count = 0;   ///< > 0: this many flowing particles instead of ⟨f⟩
  std::vector<double> mass_fractions{0.5, 0.5};  ///< per species of the model (flowing species)
  double rough_diameter = 2e-3;     ///< m
  double rough_offset_min = 1e-3;   ///< wall-to-centre distance range of rough spheres, m
  double rough_offset_max = 2e-3;
  double rough_areal_density = 0.3e6;  ///< rough spheres per m² of wall (600 on 40 × 50 mm)
  double initial_speed = 0.01;  ///< scale of the random initial velocities, m/s
  std::uint64_t seed = 1;
  double gravity = 9.81;
  bool place_particles = true;  ///< false: geometry, walls and species only (state loaded elsewhere)

  /// Half-width of the free slab for ⟨f⟩: W/2 − (largest rough offset + rough radius).
  double free_half_width() const { return 0.5 * width_y - rough_offset_max - 0.5 * rough_diameter; }
};

struct ChuteInfo {
  std::size_t flowing = 0, rough = 0;
  std::vector<std::size_t> per_species;  ///< flowing particles of each model species
  double solids_fraction = 0.0;          ///< realised ⟨f⟩ in the free slab
  int rough_species = -1;
  int relax_iterations = 0;
};

/// Builds the chute into `sim` (particles, walls, domain, motion for the fixed layer, gravity).
/// The model must be set and built; a species "rough" is added for the wall spheres.
/// `wall_material` is the material of the walls and rough spheres. Throws InputError.
ChuteInfo build_chute(const ChuteSpec& spec, Simulation& sim, int wall_material);

}  // namespace demix
