#pragma once
// Writes snapshots.h5 (layout: docs/file-formats.md) and its XDMF sidecar for ParaView.
// The file is written under a temporary name while the run goes on and renamed into place
// when the writer is closed, so that `snapshots.h5` is never a half-written file.
#include <string>
#include <vector>

#include "demix/core/particles.hpp"
#include "demix/engine/simulation.hpp"

namespace demix {

class SnapshotWriter {
 public:
  /// Creates DIR/snapshots.h5.tmp; species names go to /species_names.
  SnapshotWriter(const std::string& dir, const std::vector<std::string>& species_names);
  ~SnapshotWriter();
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  /// Appends a frame of the owned particles.
  void write(const Particles& p, double time, long long step);
  /// Appends a frame with the particles and every contact (each physical contact once).
  void write(const Simulation& sim, bool with_contacts);
  /// Flushes, closes and renames the file into place, then writes the XDMF sidecar.
  void close();
  int frames() const { return frames_; }

 private:
  std::string dir_;
  long long file_ = -1;  // hid_t
  int frames_ = 0;
  std::vector<double> times_;
  std::vector<std::size_t> counts_;
};

}  // namespace demix
