#pragma once
// `demix run`: builds the scenario from a RunConfig, steps it, and writes the run directory
// (config.toml, thermo.csv, snapshots.h5 + snapshots.xdmf), with a progress line on stderr.
#include <string>

#include "demix/engine/simulation.hpp"
#include "demix/io/run_config.hpp"

namespace demix {

struct RunOptions {
  std::string out_dir;
  bool quiet = false;
  double max_overlap_fraction = 0.2;  ///< stop when an overlap exceeds this fraction of a radius
};

/// Builds the system described by `c` into `sim` (not yet set up). Throws InputError.
void build_system(const RunConfig& c, Simulation& sim);

/// Runs to the end; returns the process exit code. Bad input throws InputError before the run
/// directory is created; a run that goes physically wrong throws SimulationError after writing a
/// diagnostic snapshot.
int execute_run(const RunConfig& c, const RunOptions& o);

}  // namespace demix
