#pragma once
// Checkpoints: everything a run needs to continue bit for bit (particles with forces and
// torques, springs with their pair keys, wall springs, wall geometry, time, step, rebuild count)
// in one HDF5 file, written under a temporary name and renamed into place.
#include <cstdint>
#include <map>
#include <string>

#include "demix/engine/simulation.hpp"

namespace demix {

/// What a driver (the runner) needs besides the engine state to continue: its phase, output
/// counters and so on, as named integers and reals (stored as attributes of the group /run).
struct CheckpointMeta {
  std::map<std::string, std::int64_t> ints;
  std::map<std::string, double> reals;
};

void write_checkpoint(const Simulation& sim, const std::string& path, const CheckpointMeta& meta = {});

/// Loads a checkpoint into `sim`, built (not set up) from the system description (model, walls,
/// motions, domain) and options that wrote it, with no particles; resumes it with the saved
/// particle rows (Simulation::resume).
/// Throws InputError naming the file if it is missing, damaged or from another system.
/// Returns the driver's metadata.
CheckpointMeta read_checkpoint(Simulation& sim, const std::string& path);

}  // namespace demix
