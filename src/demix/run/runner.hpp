#pragma once
// `demix run` and `demix resume`: build the scenario from a RunConfig, step it, and keep the run
// directory (config.toml, thermo.csv, snapshots.h5 + snapshots/ + snapshots.xdmf, checkpoints/)
// readable at every moment, with a progress line on stderr. docs/input.md and docs/file-formats.md.
#include <cstdint>
#include <string>

#include "demix/contact/time_step.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/io/run_config.hpp"

namespace demix {

struct RunOptions {
  std::string out_dir;
  bool quiet = false;
  double max_overlap_fraction = 0.2;  ///< stop when an overlap exceeds this fraction of a radius
  /// Checkpoint and stop once the step counter reaches this (as SIGTERM would); < 0: never.
  std::int64_t stop_at_step = -1;
};

/// Exit code of a run stopped by stop_at_step (SIGINT and SIGTERM give 128 + the signal).
inline constexpr int kRunStopped = 75;

/// Which species of the system build_system made of `c` are free and which prescribed: from its
/// particles, or without particles the mixture's species free and those the scenario adds (glued
/// beads, rough wall spheres) prescribed.
SpeciesRoles run_species_roles(const RunConfig& c, const Simulation& sim);

/// The time-step rule (contact/time_step.hpp) for the system build_system made of `c` (particles
/// placed or not: without particles the mixture's species are free and the species the scenario
/// adds, glued beads and rough wall spheres, prescribed), at c.expected_impact_speed. Throws
/// InputError "FILE: time step …" when refused; returns the warning, "" when none. Both say where
/// the impact speed comes from.
std::string check_run_time_step(const RunConfig& c, const Simulation& sim);

/// Runs to the end; returns the process exit code (0, kRunStopped, or 128 + signal after a
/// checkpoint on SIGINT/SIGTERM). Bad input throws InputError before the run directory is
/// created; a run that goes physically wrong throws SimulationError after writing a diagnostic
/// snapshot.
int execute_run(const RunConfig& c, const RunOptions& o);

/// Continues the run in o.out_dir from its newest valid checkpoint (older ones are tried when
/// the newest is damaged). `duration` > 0 replaces the configured duration (extends a finished
/// run). Throws InputError when there is nothing to resume from.
int resume_run(const RunOptions& o, double duration = 0.0);

}  // namespace demix
