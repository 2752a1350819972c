#pragma once
// The declarative description of a run (one TOML file), parsed and validated into structs.
// docs/input.md lists every key with its unit, default and range.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "demix/core/enum_names.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/scenario/chute.hpp"
#include "demix/scenario/filling.hpp"
#include "demix/scenario/split_bottom.hpp"

namespace demix {

/// The names of the integrators in run files ([run] integrator) and on the command line
/// (`demix collide --integrator`).
inline constexpr std::array<NamedValue<Integrator>, 2> kIntegratorNames{
    {{"verlet", Integrator::velocity_verlet}, {"rk4", Integrator::rk4}}};

struct MixtureConfig {
  std::vector<double> diameters;  ///< m; empty: the preset's species (2 mm, 3 mm)
  std::vector<double> mass_fractions{0.5, 0.5};
  double polydispersity = 0.1;  ///< radii uniform in R (1 ± p)
};

struct OutputConfig {
  double thermo_interval = 0.01;   ///< s of simulated time between thermo.csv rows
  double snapshot_interval = 0.1;  ///< s between snapshot frames (0: only the final state)
  bool contacts = false;           ///< also write every contact with each frame
  bool lammps_dump = false;        ///< also write the frames as LAMMPS text dumps (dump/part-*.lammpstrj)
  /// Checkpoints (and publication of the outputs) every this much simulated time, s (0: none on
  /// that clock); they are also written every checkpoint_wall_interval of wall time, on SIGTERM or
  /// SIGINT, and at the end of the run.
  double checkpoint_interval = 0.0;
  double checkpoint_wall_interval = 600.0;  ///< s of wall time (0: none on that clock)
  int keep_checkpoints = 2;                 ///< newest checkpoints kept in DIR/checkpoints
};

/// The scenario of a run and its geometry: one of the specs, each named by its kName ([run]
/// scenario = kName; its keys in the table [kName]).
using ScenarioSpec = std::variant<ChuteSpec, ParallelSplitBottomSpec, CircularSplitBottomSpec, ExperimentCellSpec>;

/// The scenario names in the order of ScenarioSpec's alternatives (for the run file's check).
std::vector<std::string> scenario_names();
/// The spec of the scenario called `name` with its defaults (std::invalid_argument if none is).
ScenarioSpec default_scenario(std::string_view name);
/// The kName of the spec held.
std::string_view scenario_name(const ScenarioSpec& s);

struct RunConfig {
  std::string file;  ///< where it was read from
  ScenarioSpec scenario = ChuteSpec{};
  double duration = 1.0;  ///< simulated time, s
  double dt = 1e-5;       ///< s
  Integrator integrator = Integrator::velocity_verlet;
  int threads = 0;
  std::uint64_t seed = 1;
  double skin = 0.0;  ///< m (0: automatic)
  /// m/s, for the time-step check: [run] expected_impact_speed, or when the run file does not
  /// set it the fastest impact the scenario drives (scenario_impact_speed)
  double expected_impact_speed = 0.5;
  std::string impact_speed_basis = "the default";  ///< where expected_impact_speed comes from, for messages
  double warn_steps = 20, min_steps = 8;
  std::string preset = "glass-soft";
  bool clamp_normal = false, per_contact = false;
  MixtureConfig mixture;
  SettleSpec settle;  ///< [filling]: when the poured fill counts as settled

  std::string_view scenario_name() const { return demix::scenario_name(scenario); }
  /// The spec of the scenario, which must be a Spec (std::bad_variant_access otherwise).
  template <class Spec>
  const Spec& spec() const {
    return std::get<Spec>(scenario);
  }
  template <class Spec>
  Spec& spec() {
    return std::get<Spec>(scenario);
  }
  /// The fill of a scenario that is filled and settled before the run (the split-bottom cells);
  /// nullptr for the chute.
  const FillSpec* fill() const;
  FillSpec* fill();
  bool has_filling() const { return fill() != nullptr; }
  /// Builds the scenario's geometry, walls, motions and species only, not its particles (for
  /// runs whose particles come from a checkpoint or snapshot, and the check of the geometry).
  void without_particles();
  OutputConfig output;
};

/// The fastest impact a scenario drives, m/s (docs/input.md, "Impact speed"), and how it was found:
///   chute: 7.5 m/s, the fastest impacts measured in the chutes of §2.4 (⟨f⟩ = 0.21–0.41 fall
///   steadily at ≈ 5 m/s, ⟨f⟩ = 0.60 at 0.47 m/s: a run file with a slower flow says so);
///   split-bottom cells: the larger of the pour's impacts, sqrt(2 g Δh) + 3 sqrt(2) σ_v with
///   Δh = (H − h_glued)(f / f_pour − 1) the fall of the top of the loose pour onto the settled bed
///   and σ_v the fill's initial_speed, and the relative speed of the boundaries (parallel cell
///   2 V_s; circular and experiment cells |Ω| R_s).
struct ImpactSpeed {
  double speed = 0.0;
  std::string basis;
};
ImpactSpeed scenario_impact_speed(const RunConfig& c);

/// Reads and validates a run file. Throws InputError "FILE:LINE: …; allowed: …".
RunConfig load_run_config(const std::string& path);

/// Reads and validates run-file text; messages name `name` in place of a file. Relative paths
/// in the text are taken from the working directory.
RunConfig parse_run_config(const std::string& text, const std::string& name);

/// The fully resolved configuration (every default filled in) as TOML text.
std::string resolved_toml(const RunConfig& c);

/// Builds the system described by `c` into `sys` (the contact preset, the mixture's species and
/// the scenario's geometry and particles) and the engine's options of its [run] table into
/// `opt`. load_run_config builds it without particles to validate the geometry. Throws
/// InputError.
void build_system(const RunConfig& c, System& sys, EngineOptions& opt);

/// A Simulation (not yet set up) of the system and options build_system makes of `c`.
Simulation build_simulation(const RunConfig& c);

}  // namespace demix
