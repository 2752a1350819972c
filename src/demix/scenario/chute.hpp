#pragma once
// The vertical chute of the dissertation [§2.4; ch. 5–6]: a box periodic in x (D) and z (L, the
// flow direction, gravity along −z), bounded by flat walls at y = ±W/2 that are roughened by a
// layer of fixed 2 mm spheres with centres 1–2 mm from the wall (random close packed in x–z).
// The flowing mixture is counted from the system solids fraction ⟨f⟩ (ChuteFraction), placed
// randomly without overlap and released with small random velocities.
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "demix/core/enum_names.hpp"
#include "demix/engine/system.hpp"

namespace demix {

/// What the system solids fraction ⟨f⟩ refers to, i.e. how it becomes a particle count
/// (docs/scenarios.md, "chute": the derivation).
enum class ChuteFraction {
  /// The dissertation's counts [§2.4]: the flowing solid volume is ⟨f⟩ D L (W − 2t) + 2c D L,
  /// the affine rule through its published counts (2976 flowing particles at ⟨f⟩ = 0.21, 8089
  /// at 0.60); t ≈ 3.61 mm and c ≈ 0.364 mm (dissertation_fraction_rule()).
  dissertation,
  /// ⟨f⟩ = flowing solid volume / free slab D L 2h, h = ChuteSpec::free_half_width().
  free_slab,
};

/// The names of the conventions in run files ([chute] fraction_convention).
inline constexpr std::array<NamedValue<ChuteFraction>, 2> kChuteFractionNames{
    {{"dissertation", ChuteFraction::dissertation}, {"free_slab", ChuteFraction::free_slab}}};

struct ChuteSpec {
  static constexpr std::string_view kName = "chute";  ///< [run] scenario and the table of its keys
  double depth_x = 0.040;                             ///< D, periodic, m
  double width_y = 0.050;                             ///< W, wall to wall, m
  double length_z = 0.050;                            ///< L, periodic (flow direction), m
  double solids_fraction = 0.60;  ///< ⟨f⟩ of the flowing particles, in the convention `fraction`
  ChuteFraction fraction = ChuteFraction::dissertation;
  long particle_count = 0;                       ///< > 0: this many flowing particles instead of ⟨f⟩
  std::vector<double> mass_fractions{0.5, 0.5};  ///< per species of the model (flowing species)
  double rough_diameter = 2e-3;                  ///< m
  double rough_offset_min = 1e-3;                ///< wall-to-centre distance range of rough spheres, m
  double rough_offset_max = 2e-3;
  double rough_areal_density = 0.3e6;  ///< rough spheres per m² of wall (600 on 40 × 50 mm)
  double initial_speed = 0.01;         ///< scale of the random initial velocities, m/s
  std::uint64_t seed = 1;
  double gravity = 9.81;
  bool place_particles = true;  ///< false: geometry, walls and species only (state loaded elsewhere)

  /// Half-width of the free slab between the rough layers: W/2 − (largest rough offset + rough radius).
  double free_half_width() const { return 0.5 * width_y - rough_offset_max - 0.5 * rough_diameter; }
};

/// The dissertation's count rule: flowing solid volume V_s = ⟨f⟩ D L (W − 2 inset) + 2 held D L.
struct ChuteFractionRule {
  double inset = 0.0;  ///< t, m: ⟨f⟩ refers to the slab |y| < W/2 − t
  double held = 0.0;   ///< c, m: flowing solid per wall area not counted in ⟨f⟩ (m³/m²)
};

/// t and c from the two published cases of the full-size chute (40 × 50 × 50 mm, 2 and 3 mm glass
/// 50/50 by mass, ±10 %): 2976 flowing particles at ⟨f⟩ = 0.21 and 8089 at 0.60.
ChuteFractionRule dissertation_fraction_rule();

/// Flowing solid volume (m³) that ⟨f⟩ = spec.solids_fraction asks for in spec.fraction; throws
/// InputError if the dissertation's slab does not fit in the box.
double chute_solid_volume(const ChuteSpec& spec);

/// ⟨f⟩ in spec.fraction of a flowing solid volume (the inverse of chute_solid_volume; NaN where
/// the dissertation's slab does not fit in the box).
double chute_fraction_of(const ChuteSpec& spec, double solid_volume);

/// Flowing particles per flowing species of `model`: spec.particle_count, or the count whose mean
/// volume fills chute_solid_volume(spec), split by mass fraction with the mean volume per species
/// (4/3)π r̄³ (1 + p²) of radii uniform in r̄ (1 ± p), each rounded to the nearest integer.
/// Throws InputError (mass fractions, ⟨f⟩, geometry).
std::vector<long> chute_flowing_counts(const ChuteSpec& spec, const ContactModel& model);

struct ChuteInfo {
  std::size_t flowing = 0, rough = 0;
  std::vector<std::size_t> per_species;  ///< flowing particles of each model species
  double solids_fraction = 0.0;          ///< realised ⟨f⟩ in the free slab
  double realised_fraction = 0.0;        ///< realised ⟨f⟩ in spec.fraction (placed radii)
  int rough_species = -1;
  int relax_iterations = 0;
};

/// Builds the chute into `sys` (particles, walls, domain, motion for the fixed layer, gravity).
/// The model must be set and built; a species "rough" is added for the wall spheres.
/// `wall_material` is the material of the walls and rough spheres. Throws InputError.
ChuteInfo build_chute(const ChuteSpec& spec, System& sys, int wall_material);

}  // namespace demix
