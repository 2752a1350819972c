#pragma once
// Writes snapshots.h5 (layout: docs/file-formats.md) and its XDMF sidecar for ParaView.
//
// Crash safety: frames go into segment files snapshots/part-NNNNN.h5, each written under a
// temporary name (part-NNNNN.h5.<pid>-<n>.tmp, core/atomic_file.hpp) and renamed into place when it is published (at
// every checkpoint and at the end of the run). snapshots.h5 itself is a small index whose /frames/NNNNNN are HDF5
// external links into the published segments; it is rewritten (temporary name + rename) at every publication. So a run
// killed at any moment leaves only complete, readable files under their final names; what it had not yet published is
// in *.tmp files, which `demix resume` removes. HDF5 (and h5py) follow the links transparently: readers open
// snapshots.h5 as one file.
#include <cstddef>
#include <string>
#include <vector>

#include "demix/core/particles.hpp"
#include "demix/engine/simulation.hpp"

namespace demix {

class SnapshotWriter {
 public:
  /// Starts the snapshots of run directory DIR (species names go to /species_names).
  SnapshotWriter(const std::string& dir, const std::vector<std::string>& species_names);
  /// Continues the snapshots of DIR after a restart: keeps the first `segments` published
  /// segments, which must hold exactly `frames` frames, deletes later segments and temporary
  /// files, and republishes the index. Throws InputError if the kept segments do not match.
  static SnapshotWriter resume(const std::string& dir, const std::vector<std::string>& species_names, int segments,
                               int frames);
  ~SnapshotWriter();
  SnapshotWriter(SnapshotWriter&& other) noexcept;
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(SnapshotWriter&&) = delete;

  /// Appends a frame of the owned particles.
  void write(const Particles& p, double time, long long step);
  /// Appends a frame with the particles and every contact (each physical contact once).
  void write(const Simulation& sim, bool with_contacts);
  /// Closes the open segment (if any) under its final name and rewrites snapshots.h5 and
  /// snapshots.xdmf, so that every frame written so far is readable.
  void publish();
  /// Publishes; afterwards nothing more is written.
  void close() { publish(); }

  int frames() const { return static_cast<int>(frames_.size()); }
  /// Published segment files (the open one not counted).
  int segments() const { return segments_; }

 private:
  struct FrameInfo {
    int segment;
    double time;
    std::size_t particles;
  };
  SnapshotWriter() = default;
  void open_segment();
  std::string segment_name(int k) const;

  std::string dir_;
  std::vector<std::string> species_;
  long long file_ = -1;      // hid_t of the open segment
  std::string segment_tmp_;  // its temporary name (core/atomic_file.hpp)
  int segments_ = 0;
  std::vector<FrameInfo> frames_;
};

}  // namespace demix
