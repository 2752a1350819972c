#pragma once
// The split-bottom cells of the dissertation [§2.1–2.3], filled as in §2.5.
//
//  - Parallel (linear) cell [§2.3]: x periodic (L_x), side walls at y = ±W/2, base at z = 0 split
//    at y = 0. The half y < 0 (its base, its glued beads, its side wall) moves at −V_s x̂, the
//    half y > 0 at +V_s x̂.
//  - Circular cell [§2.2]: a sector θ ∈ [0, Θ) of the annulus R_i < r < R_o, periodic in θ. The
//    base for r < R_s, its glued beads and the inner cylinder rotate at Ω about z; the base for
//    r ≥ R_s, its glued beads and the outer cylinder are fixed.
//  - Experiment cell [§2.1]: the full cylinder r < R_o (no inner wall, no periodicity), the disk
//    r < R_s rotating at Ω.
//
// The base carries a layer of glued beads (prescribed particles, centres at one radius above the
// base, randomly placed at a given projected area fraction); the base itself is two planes whose
// regions split at the line or circle (PlaneRegion). The flowing mixture is placed randomly
// without overlap in a loose pour volume above the glued layer; filling.hpp lets it settle and
// then starts the motions.
//
// Fill height: H is measured from the base (z = 0). The flowing particles are counted so that at
// the settled solids fraction they occupy the layer between the top of the glued beads
// (z = largest glued diameter) and H over the whole base area.
#include <array>
#include <cstdint>
#include <numbers>
#include <string_view>
#include <vector>

#include "demix/core/enum_names.hpp"
#include "demix/engine/system.hpp"

namespace demix {

/// Initial conditions of §2.1: (I) mixed fill; (II) mixture with an overburden of the floating
/// (largest) species on top; (III) a thin mixed layer on a base of the sinking (smallest) species.
enum class InitialCondition { mixed, overburden, layered };

/// The names of the initial conditions in run files ([filling] initial_condition).
inline constexpr std::array<NamedValue<InitialCondition>, 3> kInitialConditionNames{
    {{"mixed", InitialCondition::mixed},
     {"overburden", InitialCondition::overburden},
     {"layered", InitialCondition::layered}}};

struct FillSpec {
  double height = 0.030;               ///< H, fill height above the base, m
  double solids_fraction = 0.60;       ///< settled ⟨f⟩ used to count the particles
  long particle_count = 0;             ///< > 0: this many flowing particles (condition I only)
  double pour_solids_fraction = 0.45;  ///< loose solids fraction at which they are placed
  InitialCondition initial_condition = InitialCondition::mixed;
  double overburden = 0.005;                     ///< II: thickness Δh of the floating species on top, m
  double mixed_layer = 0.005;                    ///< III: thickness of the mixed layer on top, m
  double initial_speed = 0.0;                    ///< standard deviation of the initial velocity components, m/s
  std::vector<double> mass_fractions{0.5, 0.5};  ///< of the mixture, per flowing species
  std::uint64_t seed = 1;
  double gravity = 9.81;  ///< along −z, m/s²
};

struct GluedLayerSpec {
  double diameter_min = 2e-3;  ///< glued bead diameters uniform in [min, max], m
  double diameter_max = 2e-3;
  double area_fraction = 0.6;  ///< projected bead area per area of the base outside the groove
  /// A bead-free groove along the split: a bead of radius r keeps its centre at least
  /// 2 sqrt(r R_max) from the split (R_max: the largest flowing radius), the horizontal reach of
  /// the bead to a grain resting on the base. No grain on the base can then touch beads of both
  /// halves at once, where the halves' motion would squeeze it kinematically. false: beads reach
  /// up to the split (their centres at least r from it, so that the halves' beads never meet).
  bool split_groove = true;
};

struct ParallelSplitBottomSpec {
  static constexpr std::string_view kName = "parallel_split_bottom";  ///< [run] scenario and the table of its keys
  double length_x = 0.021;                                            ///< L_x, periodic (streamwise), m
  double width_y = 0.050;                                             ///< W, side walls at y = ±W/2, m
  double speed = 0.01;  ///< V_s: the half y < 0 moves at −V_s x̂, the half y > 0 at +V_s x̂, m/s
  GluedLayerSpec glued{1.5e-3, 2e-3, 0.6};
  FillSpec fill;
  bool place_particles = true;  ///< false: geometry, walls, motions and species only
};

struct CircularSplitBottomSpec {
  static constexpr std::string_view kName = "circular_split_bottom";  ///< [run] scenario and the table of its keys
  double r_inner = 0.095;                       ///< R_i, inner cylinder (rotating); 0: none (full disk)
  double r_outer = 0.145;                       ///< R_o, outer cylinder (fixed), m
  double r_split = 0.121;                       ///< R_s, m
  double omega = 0.15;                          ///< Ω of the inner base, its glued beads and the inner wall, rad/s
  double sector_angle = std::numbers::pi / 10;  ///< Θ, periodic in θ ∈ [0, Θ); 0: the full circle
  GluedLayerSpec glued;
  FillSpec fill;
  bool place_particles = true;
};

/// The experiment's fill (H = 35 mm, within the 30–40 mm of §2.1).
inline FillSpec experiment_fill() {
  FillSpec f;
  f.height = 0.035;
  return f;
}

struct ExperimentCellSpec {
  static constexpr std::string_view kName = "experiment_cell";  ///< [run] scenario and the table of its keys
  double r_outer = 0.145;                                       ///< m
  double r_split = 0.121;                                       ///< m
  double omega = 2.0 * std::numbers::pi * 0.01;                 ///< 0.01 rev/s, rad/s
  GluedLayerSpec glued;
  FillSpec fill = experiment_fill();
  bool place_particles = true;
};

struct SplitBottomInfo {
  std::size_t flowing = 0, glued = 0;
  std::vector<std::size_t> glued_per_motion;  ///< glued beads of each motion group
  std::vector<std::size_t> per_species;       ///< flowing particles of each flowing species
  int glued_species = -1;
  double base_area = 0.0;             ///< m² (the sector's for the circular cell)
  double glued_top = 0.0;             ///< z of the top of the glued layer (largest glued diameter), m
  double pour_top = 0.0;              ///< top of the volume the particles were placed in, m
  double pour_solids_fraction = 0.0;  ///< realised solids fraction in the pour volume
  int relax_iterations = 0;
};

/// Builds the cells into `sys` (particles, walls, domain, motions, gravity). The model must be
/// set and built with the flowing species; a species "glued" is added. `wall_material` is the
/// material of the walls and glued beads. Throws InputError.
SplitBottomInfo build_parallel_split_bottom(const ParallelSplitBottomSpec& spec, System& sys, int wall_material);
SplitBottomInfo build_circular_split_bottom(const CircularSplitBottomSpec& spec, System& sys, int wall_material);
SplitBottomInfo build_experiment_cell(const ExperimentCellSpec& spec, System& sys, int wall_material);

}  // namespace demix
