#include "model/mesh_topology.h"

#include <gtest/gtest.h>

#include <random>

namespace deepcap {
namespace {

// Two right triangles sharing the edge 1-2, a separate triangle 4-5-6, an unreferenced vertex 3.
Mesh SmallMesh() {
  Mesh mesh;
  mesh.vertices = {{0, 0, 0},  {3, 0, 0},  {0, 4, 0},  {9, 9, 9},
                   {10, 0, 0}, {11, 0, 0}, {10, 1, 0}, {3, 4, 0}};
  mesh.faces = {{0, 1, 2}, {1, 7, 2}, {4, 5, 6}};
  return mesh;
}

TEST(MeshTopology, AdjacencyAndComponents) {
  const Mesh mesh = SmallMesh();
  const VertexAdjacency adjacency = ComputeVertexAdjacency(mesh);
  ASSERT_EQ(adjacency.NumVertices(), 8);
  const auto neighbours = [&](int v) {
    return std::vector<int>(adjacency.neighbor.begin() + adjacency.begin[v],
                            adjacency.neighbor.begin() + adjacency.begin[v + 1]);
  };
  EXPECT_EQ(neighbours(0), (std::vector<int>{1, 2}));
  EXPECT_EQ(neighbours(1), (std::vector<int>{0, 2, 7}));
  EXPECT_EQ(neighbours(3), std::vector<int>{});
  const MeshComponents components = ComputeMeshComponents(adjacency);
  EXPECT_EQ(components.count, 2);
  EXPECT_EQ(components.component, (std::vector<int>{0, 0, 0, -1, 1, 1, 1, 0}));
}

TEST(MeshTopology, HopSearchStopsWhenAsked) {
  // A 2 x 10 strip, vertex (x, y) = 2x + y, quads split along (x,0)-(x+1,1).
  Mesh strip;
  for (int x = 0; x < 10; ++x) {
    strip.vertices.emplace_back(x, 0, 0);
    strip.vertices.emplace_back(x, 1, 0);
  }
  for (int x = 0; x < 9; ++x) {
    strip.faces.emplace_back(2 * x, 2 * x + 2, 2 * x + 3);
    strip.faces.emplace_back(2 * x, 2 * x + 3, 2 * x + 1);
  }
  const VertexAdjacency adjacency = ComputeVertexAdjacency(strip);
  HopSearch search(adjacency);
  search.Run(0, [](int depth) { return depth < 3; });
  EXPECT_EQ(search.Hops(0), 0);
  EXPECT_EQ(search.Hops(6), 3);                      // (3, 0)
  EXPECT_EQ(search.Hops(7), 3);                      // (3, 1) via the diagonals
  EXPECT_EQ(search.Hops(8), HopSearch::kUnreached);  // depth 4 not expanded
  EXPECT_EQ(search.Visited().size(), 8u);
  search.Run(19, [](int) { return true; });
  EXPECT_EQ(search.Hops(0), 9);  // (9,1) -> (0,0) down the diagonals
  EXPECT_EQ(search.Visited().size(), 20u);

  std::vector<int> hops, nearest;
  // Sources (0,0) and (4,0): (2,0) is 2 hops from both; the higher source index wins.
  NearestSourceByHops(adjacency, {0, 8}, &hops, &nearest);
  EXPECT_EQ(hops[4], 2);
  EXPECT_EQ(nearest[4], 1);
  NearestSourceByHops(adjacency, {8, 0}, &hops, &nearest);
  EXPECT_EQ(nearest[4], 1);
  EXPECT_EQ(nearest[2], 1);  // (1,0): 1 hop from (0,0)
  EXPECT_EQ(nearest[19], 0);
}

TEST(MeshTopology, GeodesicVoronoiAndAreas) {
  const Mesh mesh = SmallMesh();
  const VertexAdjacency adjacency = ComputeVertexAdjacency(mesh);
  std::vector<double> distance(mesh.NumVertices(), std::numeric_limits<double>::infinity());
  std::vector<int> label(mesh.NumVertices(), -1);
  LowerGeodesicDistances(mesh, adjacency, 0, 0, &distance, &label);
  EXPECT_DOUBLE_EQ(distance[1], 3.0);
  EXPECT_DOUBLE_EQ(distance[7], 7.0);  // 0 -> 1 -> 7 (3 + 4) equals 0 -> 2 -> 7 (4 + 3)
  EXPECT_EQ(label[4], -1);
  LowerGeodesicDistances(mesh, adjacency, 7, 1, &distance, &label);
  EXPECT_EQ(label, (std::vector<int>{0, 0, 1, -1, -1, -1, -1, 1}));  // 2 is 3 from 7, 4 from 0
  EXPECT_DOUBLE_EQ(distance[2], 3.0);
  const std::vector<double> area = VertexAreas(mesh);
  EXPECT_DOUBLE_EQ(area[0], 2.0);  // a third of the 3-4-5 triangle
  EXPECT_DOUBLE_EQ(area[1], 4.0);
  EXPECT_DOUBLE_EQ(area[3], 0.0);
  EXPECT_DOUBLE_EQ(area[4], 0.5 / 3);
}

TEST(MeshTopology, PointGridMatchesBruteForce) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-100, 100);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 2000; ++i) points.emplace_back(u(rng), 0.1 * u(rng), u(rng));
  points.push_back(points[17]);  // a duplicate: the lower index must win
  const PointGrid grid(points);
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3d query = q == 0 ? points[17] : Eigen::Vector3d(u(rng), u(rng), 2 * u(rng));
    const auto accept = [&](int i) { return i % 3 != q % 3; };
    int best = -1;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      const double d2 = (points[i] - query).squaredNorm();
      if (accept(i) && d2 < best_d2) best = i, best_d2 = d2;
    }
    EXPECT_EQ(grid.Closest(query, accept), best) << q;
  }
  EXPECT_EQ(grid.Closest(points[17], [](int) { return true; }), 17);
  EXPECT_EQ(grid.Closest(Eigen::Vector3d::Zero(), [](int) { return false; }), -1);
}

}  // namespace
}  // namespace deepcap
