#include "demix/analysis/clusters.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace demix::analysis {

UnionFind::UnionFind(std::size_t n) : parent_(n), size_(n, 1) { std::iota(parent_.begin(), parent_.end(), 0); }

std::size_t UnionFind::find(std::size_t a) {
  while (parent_[a] != a) {
    parent_[a] = parent_[parent_[a]];  // path halving
    a = parent_[a];
  }
  return a;
}

bool UnionFind::unite(std::size_t a, std::size_t b) {
  a = find(a);
  b = find(b);
  if (a == b) return false;
  if (size_[a] < size_[b]) std::swap(a, b);
  parent_[b] = a;
  size_[a] += size_[b];
  return true;
}

namespace {

/// Union–find over the frame's nodes; returns the number of edges used.
int join_contacts(const Frame& f, bool include_fixed, const std::string& source, UnionFind& uf,
                  std::vector<char>& node) {
  const std::size_t n = f.size();
  node.assign(n, 0);
  std::unordered_map<std::int64_t, std::size_t> index;
  index.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    index.emplace(f.id[i], i);
    node[i] = include_fixed || f.motion[i] < 0;
  }
  int edges = 0;
  for (const Contact& c : f.contacts) {
    if (c.id_j < 0) continue;  // a wall is not a particle
    const auto a = index.find(c.id_i), b = index.find(c.id_j);
    if (a == index.end() || b == index.end()) {
      throw InputError(
          fmt::format("{}: frame at t = {} (step {}): a contact names particle {}, which is not in the "
                      "frame",
                      source, f.time, f.step, a == index.end() ? c.id_i : c.id_j));
    }
    if (!node[a->second] || !node[b->second]) continue;
    uf.unite(a->second, b->second);
    ++edges;
  }
  return edges;
}

}  // namespace

std::vector<int> cluster_labels(const Frame& f, bool include_fixed, const std::string& source) {
  UnionFind uf(f.size());
  std::vector<char> node;
  join_contacts(f, include_fixed, source, uf, node);
  std::vector<int> label(f.size(), -1);
  std::unordered_map<std::size_t, int> root_label;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!node[i]) continue;
    const auto [it, fresh] = root_label.emplace(uf.find(i), static_cast<int>(root_label.size()));
    label[i] = it->second;
  }
  return label;
}

FrameClusters frame_clusters(const Frame& f, bool include_fixed, const std::string& source) {
  UnionFind uf(f.size());
  std::vector<char> node;
  FrameClusters out;
  out.time = f.time;
  out.step = f.step;
  out.edges = join_contacts(f, include_fixed, source, uf, node);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!node[i]) continue;
    ++out.particles;
    if (uf.find(i) == i) out.sizes.push_back(static_cast<int>(uf.size_of(i)));
  }
  std::sort(out.sizes.begin(), out.sizes.end(), std::greater<>());
  return out;
}

ClusterSeries compute_clusters(const Dataset& d, const ClusterOptions& o) {
  ClusterSeries s;
  for (const Frame& f : d.frames) {
    if (!(f.time >= o.t_from && f.time <= o.t_to)) continue;
    if (!f.has_contacts) {
      throw InputError(
          fmt::format("{}: frame at t = {} (step {}) has no contacts: clusters need contact data (our "
                      "runs: [output] contacts = true; LAMMPS/LIGGGHTS: --contacts CONTACTS.dump)",
                      d.source, f.time, f.step));
    }
    s.frames.push_back(frame_clusters(f, o.include_fixed, d.source));
    for (int n : s.frames.back().sizes) ++s.size_counts[n];
    s.particle_total += s.frames.back().particles;
  }
  if (s.frames.empty()) {
    throw InputError(fmt::format("{}: no frame with {} <= t <= {} ({} frames in the file)", d.source, o.t_from, o.t_to,
                                 d.frames.size()));
  }
  return s;
}

void write_clusters_csv(const ClusterSeries& s, const std::string& path) {
  NumericTable t;
  t.head = {"time",
            "step",
            "particles",
            "contacts",
            "clusters",
            "largest",
            "largest_fraction",
            "mean_size",
            "mean_size_weighted"};
  for (const FrameClusters& f : s.frames) {
    const double n = f.particles, k = static_cast<double>(f.sizes.size());
    double sq = 0.0;
    for (int c : f.sizes) sq += static_cast<double>(c) * c;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    t.rows.push_back({f.time, static_cast<double>(f.step), n, static_cast<double>(f.edges), k,
                      static_cast<double>(f.largest()), n > 0 ? f.largest_fraction() : nan, k > 0 ? n / k : nan,
                      n > 0 ? sq / n : nan});
  }
  write_file_atomically(path, table_csv_text(t));
}

void write_cluster_sizes_csv(const ClusterSeries& s, const std::string& path) {
  NumericTable t;
  t.head = {"size", "clusters", "clusters_per_frame", "particle_fraction"};
  const double frames = static_cast<double>(s.frames.size());
  for (const auto& [size, count] : s.size_counts) {
    const double c = static_cast<double>(count);
    t.rows.push_back({static_cast<double>(size), c, c / frames,
                      s.particle_total > 0 ? size * c / static_cast<double>(s.particle_total) : 0.0});
  }
  write_file_atomically(path, table_csv_text(t));
}

}  // namespace demix::analysis
