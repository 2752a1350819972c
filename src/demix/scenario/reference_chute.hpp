#pragma once
// The reference benchmark workload (shared/bench/WORKLOAD.md): the dissertation's chute at
// ⟨f⟩ = 0.60, 2 mm + 3 mm glass (soft preset, E = 76 GPa/751), dt = 1e-5 s, rough walls.
// For more particles the box is replicated along x (the depth grows with N).
#include <string>

#include "demix/engine/simulation.hpp"
#include "demix/scenario/chute.hpp"

namespace demix {

struct ReferenceChute {
  ChuteInfo info;
  int flowing_species_count = 2;
};

/// Builds the workload with about `flowing` flowing particles (8080 for the standard box).
/// place = false: model, walls and domain only (particles come from a saved state). Sets the
/// workload's time step in `opt`.
ReferenceChute build_reference_chute(System& sys, EngineOptions& opt, long flowing, std::uint64_t seed = 1,
                                     bool place = true);

/// Writes the current state as a LAMMPS data file plus an input script that runs `steps` steps
/// of the same model (pair_style granular: hertz/material, damping tsuji, tangential mindlin;
/// fix wall/gran for the flat walls; rough spheres frozen). Files: DIR/chute.data, DIR/in.chute.
void write_lammps_workload(const Simulation& sim, int rough_species, const std::string& dir, long steps, double skin);

/// Tiles the owned particles `copies` times along x with period `length_x` (a replicated chute):
/// copy c is shifted by c × length_x and its ids by c × (largest id + 1).
void replicate_along_x(Particles& p, double length_x, int copies);

/// Peak resident set size of this process, bytes (Linux VmHWM), or 0 if unknown.
long peak_rss_bytes();

}  // namespace demix

namespace demix {

/// Saves the owned particles (ids, species, motion, radii, masses, positions, velocities, spins)
/// to a binary file, atomically (temporary name, then rename). A cache for benchmarks; runs use
/// HDF5 checkpoints.
void save_particle_state(const Particles& p, double time, const std::string& path);
/// Loads a file written by save_particle_state into an empty store; returns its time.
/// Throws InputError if the file is missing, truncated or not such a file.
double load_particle_state(Particles& p, const std::string& path);

}  // namespace demix
