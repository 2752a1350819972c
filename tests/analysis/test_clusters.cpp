// Contact clusters (SPEC §3.3): connected components of known contact graphs.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "demix/analysis/clusters.hpp"
#include "demix/core/error.hpp"

using namespace demix::analysis;

namespace {

/// A frame of n particles with ids 10, 11, …, the listed motion, and contacts between the given
/// index pairs (and wall contacts of the listed particles).
Frame graph(int n, const std::vector<std::pair<int, int>>& edges, const std::vector<int>& fixed = {},
            const std::vector<int>& wall = {}) {
  Frame f;
  f.has_contacts = true;
  for (int i = 0; i < n; ++i) {
    f.id.push_back(10 + i);
    f.species.push_back(0);
    f.motion.push_back(std::find(fixed.begin(), fixed.end(), i) != fixed.end() ? 0 : -1);
    f.radius.push_back(1e-3);
    f.pos.push_back({0.003 * i, 0, 0});
    f.vel.push_back({});
    f.omega.push_back({});
  }
  for (const auto& [a, b] : edges) {
    Contact c;
    c.id_i = 10 + a;
    c.id_j = 10 + b;
    f.contacts.push_back(c);
  }
  for (int a : wall) {
    Contact c;
    c.id_i = 10 + a;
    c.id_j = -1;
    f.contacts.push_back(c);
  }
  return f;
}

}  // namespace

TEST(Clusters, UnionFindJoinsAndCounts) {
  UnionFind uf(6);
  EXPECT_TRUE(uf.unite(0, 1));
  EXPECT_TRUE(uf.unite(2, 1));
  EXPECT_FALSE(uf.unite(0, 2));  // already one set
  EXPECT_TRUE(uf.unite(4, 5));
  EXPECT_EQ(uf.find(0), uf.find(2));
  EXPECT_NE(uf.find(0), uf.find(3));
  EXPECT_EQ(uf.size_of(2), 3u);
  EXPECT_EQ(uf.size_of(3), 1u);
  EXPECT_EQ(uf.size_of(5), 2u);
}

TEST(Clusters, ChainIsOneCluster) {
  const Frame f = graph(5, {{0, 1}, {1, 2}, {2, 3}, {3, 4}});
  const FrameClusters c = frame_clusters(f, false);
  EXPECT_EQ(c.particles, 5);
  EXPECT_EQ(c.edges, 4);
  EXPECT_EQ(c.sizes, std::vector<int>{5});
  EXPECT_DOUBLE_EQ(c.largest_fraction(), 1.0);
}

TEST(Clusters, RingIsOneClusterWithAsManyContactsAsParticles) {
  const Frame f = graph(6, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}});
  const FrameClusters c = frame_clusters(f, false);
  EXPECT_EQ(c.edges, 6);
  EXPECT_EQ(c.sizes, std::vector<int>{6});
}

TEST(Clusters, TwoComponentsAndIsolatedParticles) {
  // {0,1,2} (a triangle), {3,4}, and 5, 6 alone: sizes 3, 2, 1, 1; largest 3/7.
  const Frame f = graph(7, {{0, 1}, {1, 2}, {2, 0}, {4, 3}});
  const FrameClusters c = frame_clusters(f, false);
  EXPECT_EQ(c.particles, 7);
  EXPECT_EQ(c.sizes, (std::vector<int>{3, 2, 1, 1}));
  EXPECT_DOUBLE_EQ(c.largest_fraction(), 3.0 / 7.0);
  const std::vector<int> label = cluster_labels(f, false);
  EXPECT_EQ(label, (std::vector<int>{0, 0, 0, 1, 1, 2, 3}));
}

TEST(Clusters, WallContactsAreNotEdgesAndFixedParticlesAreExcludedByDefault) {
  // 0-1 and 3-4 both touch the fixed particle 2, and 0 and 4 touch a wall. Free particles only:
  // two clusters of 2 (N = 4); with the fixed particle as a node: one cluster of 5.
  const Frame f = graph(5, {{0, 1}, {1, 2}, {2, 3}, {3, 4}}, {2}, {0, 4});
  const FrameClusters free_only = frame_clusters(f, false);
  EXPECT_EQ(free_only.particles, 4);
  EXPECT_EQ(free_only.edges, 2);
  EXPECT_EQ(free_only.sizes, (std::vector<int>{2, 2}));
  EXPECT_EQ(cluster_labels(f, false)[2], -1);
  const FrameClusters all = frame_clusters(f, true);
  EXPECT_EQ(all.particles, 5);
  EXPECT_EQ(all.edges, 4);
  EXPECT_EQ(all.sizes, std::vector<int>{5});
}

TEST(Clusters, SeriesAndSizeDistribution) {
  Dataset d;
  d.source = "test";
  d.species_names = {"a"};
  d.frames.push_back(graph(4, {{0, 1}}));          // sizes 2, 1, 1
  d.frames.push_back(graph(4, {{0, 1}, {2, 3}}));  // sizes 2, 2
  d.frames.push_back(graph(4, {{0, 1}, {1, 2}, {2, 3}}));
  for (std::size_t k = 0; k < d.frames.size(); ++k) d.frames[k].time = 0.5 * static_cast<double>(k);
  ClusterOptions o;
  o.t_to = 0.6;  // the first two frames
  const ClusterSeries s = compute_clusters(d, o);
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_EQ(s.particle_total, 8);
  EXPECT_EQ(s.size_counts.at(1), 2);
  EXPECT_EQ(s.size_counts.at(2), 3);
  EXPECT_EQ(s.size_counts.count(4), 0u);
  EXPECT_DOUBLE_EQ(s.frames[0].largest_fraction(), 0.5);
  o.t_from = 2.0;
  o.t_to = 3.0;
  EXPECT_THROW(compute_clusters(d, o), demix::InputError);  // empty window
  d.frames[0].has_contacts = false;
  EXPECT_THROW(compute_clusters(d, ClusterOptions{}), demix::InputError);
}

TEST(Clusters, UnknownIdIsInputError) {
  Frame f = graph(3, {{0, 1}});
  f.contacts[0].id_j = 99;
  try {
    frame_clusters(f, false, "dump.txt");
    FAIL() << "expected InputError";
  } catch (const demix::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dump.txt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
  }
}

// Random graphs: union–find agrees with a breadth-first search of the same graph.
TEST(Clusters, RandomGraphsAgreeWithBreadthFirstSearch) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 60;
    std::uniform_int_distribution<int> pick(0, n - 1);
    std::vector<std::pair<int, int>> edges;
    for (int k = 0; k < 40; ++k) {
      const int a = pick(rng), b = pick(rng);
      if (a != b) edges.emplace_back(a, b);
    }
    std::vector<std::vector<int>> adj(n);
    for (const auto& [a, b] : edges) {
      adj[static_cast<std::size_t>(a)].push_back(b);
      adj[static_cast<std::size_t>(b)].push_back(a);
    }
    std::vector<int> comp(n, -1), sizes;
    for (int s = 0; s < n; ++s) {
      if (comp[static_cast<std::size_t>(s)] >= 0) continue;
      const int id = static_cast<int>(sizes.size());
      sizes.push_back(0);
      std::vector<int> queue{s};
      comp[static_cast<std::size_t>(s)] = id;
      while (!queue.empty()) {
        const int u = queue.back();
        queue.pop_back();
        ++sizes.back();
        for (int v : adj[static_cast<std::size_t>(u)]) {
          if (comp[static_cast<std::size_t>(v)] < 0) {
            comp[static_cast<std::size_t>(v)] = id;
            queue.push_back(v);
          }
        }
      }
    }
    std::sort(sizes.begin(), sizes.end(), std::greater<>());
    const Frame f = graph(n, edges);
    EXPECT_EQ(frame_clusters(f, false).sizes, sizes);
    const std::vector<int> label = cluster_labels(f, false);
    for (const auto& [a, b] : edges) EXPECT_EQ(label[static_cast<std::size_t>(a)], label[static_cast<std::size_t>(b)]);
  }
}
