#pragma once
// The phases of a run, recorded in RUN_DIR/phases.json (docs/file-formats.md): the pour of a
// split-bottom fill (t = 0), the moment it met the settle criterion, and the start of the shear
// (the boundary motion; a chute flows from t = 0), each with its simulated time and step. The
// runner rewrites the file atomically whenever a phase begins and on resume, so that it always
// matches the outputs beside it; `demix analyze` reads it to skip the pour by default.
#include <cstdint>
#include <optional>
#include <string>

namespace demix {

struct PhaseMark {
  double time = 0.0;      ///< simulated time, s
  std::int64_t step = 0;  ///< step counter
};

struct RunPhases {
  std::string scenario;
  std::string phase;                 ///< the phase the run is in: "settling" or "shearing"
  std::optional<PhaseMark> fill;     ///< the fill poured (split-bottom cells); none for a chute
  std::optional<PhaseMark> settled;  ///< the fill met the settle criterion; none before
  double settle_kinetic_energy = 0;  ///< J per flowing particle when settled (NaN if unknown)
  std::optional<PhaseMark> shear;    ///< the shear (boundary motion, the chute's flow) starts; none before
};

/// Writes DIR/phases.json (via a temporary file and a rename).
void write_phases(const std::string& dir, const RunPhases& phases);

/// Reads DIR/phases.json; none when there is no such file (a run of an older demix).
/// Throws InputError naming the file when it cannot be parsed.
std::optional<RunPhases> read_phases(const std::string& dir);

}  // namespace demix
