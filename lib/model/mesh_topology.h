// Vertex connectivity of a triangle mesh and the searches over it that the embedded graph needs:
// hop distances (the original's "geodesic" distance), Dijkstra over edge lengths, connected
// components, and a uniform grid for closest-vertex queries.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <vector>

#include "model/mesh.h"

namespace deepcap {

// Vertex neighbours over the mesh edges, in CSR form: the neighbours of vertex i are
// neighbor[begin[i] .. begin[i + 1]), sorted and unique.
struct VertexAdjacency {
  std::vector<int> begin;
  std::vector<int> neighbor;

  int NumVertices() const { return static_cast<int>(begin.size()) - 1; }
  int Degree(int i) const { return begin[i + 1] - begin[i]; }
};

VertexAdjacency ComputeVertexAdjacency(const Mesh& mesh);

// Connected components over the mesh edges. Vertices used by no face get component -1 and are
// not counted. Components are numbered in the order of their lowest vertex.
struct MeshComponents {
  std::vector<int> component;  // per vertex, or -1 for an isolated (unreferenced) vertex
  int count = 0;
};

MeshComponents ComputeMeshComponents(const VertexAdjacency& adjacency);

// Breadth-first search from one vertex that reuses its buffers between calls (one search per
// graph node). After Run, Hops(v) is the hop count from the source for every visited vertex
// (kUnreached otherwise) and Visited() lists them in BFS order.
class HopSearch {
 public:
  static constexpr int kUnreached = std::numeric_limits<int>::max();

  explicit HopSearch(const VertexAdjacency& adjacency);

  // Expands level by level from `source`; before expanding level L + 1 it calls
  // `keep_going(L)` and stops when it returns false (or when the component is exhausted).
  void Run(int source, const std::function<bool(int depth)>& keep_going);

  int Hops(int v) const { return stamp_[v] == run_ ? hops_[v] : kUnreached; }
  const std::vector<int>& Visited() const { return visited_; }

 private:
  const VertexAdjacency& adjacency_;
  std::vector<int> hops_;
  std::vector<int> stamp_;
  std::vector<int> visited_;
  int run_ = 0;
};

// Multi-source breadth-first search: per vertex the hop count to the nearest source
// (HopSearch::kUnreached where none is reachable) and the nearest source's index in `sources`;
// among equally near sources the highest index wins (as the original's `d <= dmin` scan does).
void NearestSourceByHops(const VertexAdjacency& adjacency, const std::vector<int>& sources,
                         std::vector<int>* hops, std::vector<int>* nearest);

// Dijkstra over edge lengths that lowers `distance` (and sets `label`) only where the path from
// `source` is shorter than the value already there, so calling it once per new source builds a
// multi-source geodesic Voronoi labelling incrementally (farthest-point sampling).
void LowerGeodesicDistances(const Mesh& mesh, const VertexAdjacency& adjacency, int source,
                            int source_label, std::vector<double>* distance,
                            std::vector<int>* label);

// Per-vertex area: a third of the area of every face using the vertex (mm²).
std::vector<double> VertexAreas(const Mesh& mesh);

// Uniform grid over points for closest-point queries with a filter.
class PointGrid {
 public:
  explicit PointGrid(const std::vector<Eigen::Vector3d>& points, int points_per_cell = 4);

  // The point closest to `query` among those `accept` admits; ties go to the lowest index.
  // Returns -1 when no point is admitted.
  int Closest(const Eigen::Vector3d& query, const std::function<bool(int)>& accept) const;

 private:
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const;
  int CellIndex(const Eigen::Vector3i& c) const {
    return (c.z() * dims_.y() + c.y()) * dims_.x() + c.x();
  }

  const std::vector<Eigen::Vector3d>& points_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double cell_size_ = 1.0;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<int> cell_begin_;
  std::vector<int> cell_points_;
};

}  // namespace deepcap
