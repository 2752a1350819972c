#pragma once
// Contact clusters (SPEC §3.3): the connected components of each frame's contact graph (nodes:
// particles; edges: particle–particle contacts), found by union–find; the cluster-size
// distribution N_c/N and the largest cluster N_cm/N over time. Wall contacts (id_j < 0) are not
// edges. By default only free particles are nodes (a rough wall of fixed spheres would otherwise
// join every cluster that touches it); `include_fixed` makes prescribed particles nodes too.
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "demix/analysis/dataset.hpp"

namespace demix::analysis {

/// Disjoint sets over 0 … n − 1 with path halving and union by size.
class UnionFind {
 public:
  explicit UnionFind(std::size_t n);
  std::size_t find(std::size_t a);
  /// Joins the sets of a and b; returns false if they were already one.
  bool unite(std::size_t a, std::size_t b);
  std::size_t size_of(std::size_t a) { return size_[find(a)]; }

 private:
  std::vector<std::size_t> parent_, size_;
};

struct ClusterOptions {
  bool include_fixed = false;
  double t_from = -std::numeric_limits<double>::infinity();
  double t_to = std::numeric_limits<double>::infinity();
};

/// The clusters of one frame.
struct FrameClusters {
  double time = 0.0;
  std::int64_t step = 0;
  int particles = 0;       ///< N: the nodes (counted particles)
  int edges = 0;           ///< particle–particle contacts between nodes
  std::vector<int> sizes;  ///< N_c of every cluster, largest first (isolated particles are size 1)
  int largest() const { return sizes.empty() ? 0 : sizes.front(); }
  double largest_fraction() const { return particles > 0 ? static_cast<double>(largest()) / particles : 0.0; }
};

/// Cluster label (0 … clusters − 1, numbered by first appearance) of each particle of the frame;
/// −1 for particles that are not nodes. Throws InputError (naming `source` and the frame) if a
/// contact names an id that is not in the frame.
std::vector<int> cluster_labels(const Frame& f, bool include_fixed, const std::string& source = "frame");

/// Sizes and counts of the frame's clusters.
FrameClusters frame_clusters(const Frame& f, bool include_fixed, const std::string& source = "frame");

struct ClusterSeries {
  std::vector<FrameClusters> frames;
  /// Number of clusters of each size N_c, summed over the frames.
  std::map<int, long> size_counts;
  long particle_total = 0;  ///< Σ over frames of N
};

/// The clusters of every frame with t_from ≤ t ≤ t_to. Throws InputError if there is no such frame
/// or a frame in the window has no contact data.
ClusterSeries compute_clusters(const Dataset& d, const ClusterOptions& o);

/// One row per frame: time, step, particles, contacts, clusters, largest, largest_fraction,
/// mean_size (N / clusters), mean_size_weighted (Σ N_c² / N).
void write_clusters_csv(const ClusterSeries& s, const std::string& path);

/// One row per cluster size: size, clusters (over all frames), clusters_per_frame,
/// particle_fraction (Σ N_c over clusters of this size / Σ N over frames).
void write_cluster_sizes_csv(const ClusterSeries& s, const std::string& path);

}  // namespace demix::analysis
