#include "model/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

namespace deepcap {

VertexAdjacency ComputeVertexAdjacency(const Mesh& mesh) {
  const int n = mesh.NumVertices();
  std::vector<std::pair<int, int>> directed;
  directed.reserve(mesh.faces.size() * 6);
  for (const Eigen::Vector3i& f : mesh.faces) {
    for (int c = 0; c < 3; ++c) {
      const int a = f[c], b = f[(c + 1) % 3];
      if (a == b) continue;
      directed.emplace_back(a, b);
      directed.emplace_back(b, a);
    }
  }
  std::sort(directed.begin(), directed.end());
  directed.erase(std::unique(directed.begin(), directed.end()), directed.end());
  VertexAdjacency adjacency;
  adjacency.begin.assign(n + 1, 0);
  adjacency.neighbor.reserve(directed.size());
  for (const auto& [a, b] : directed) {
    ++adjacency.begin[a + 1];
    adjacency.neighbor.push_back(b);
  }
  for (int i = 0; i < n; ++i) adjacency.begin[i + 1] += adjacency.begin[i];
  return adjacency;
}

MeshComponents ComputeMeshComponents(const VertexAdjacency& adjacency) {
  const int n = adjacency.NumVertices();
  MeshComponents result;
  result.component.assign(n, -1);
  std::vector<int> stack;
  for (int seed = 0; seed < n; ++seed) {
    if (result.component[seed] >= 0 || adjacency.Degree(seed) == 0) continue;
    const int id = result.count++;
    result.component[seed] = id;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int e = adjacency.begin[v]; e < adjacency.begin[v + 1]; ++e) {
        const int w = adjacency.neighbor[e];
        if (result.component[w] < 0) {
          result.component[w] = id;
          stack.push_back(w);
        }
      }
    }
  }
  return result;
}

HopSearch::HopSearch(const VertexAdjacency& adjacency)
    : adjacency_(adjacency),
      hops_(adjacency.NumVertices(), 0),
      stamp_(adjacency.NumVertices(), 0) {}

void HopSearch::Run(int source, const std::function<bool(int depth)>& keep_going) {
  ++run_;
  visited_.clear();
  visited_.push_back(source);
  stamp_[source] = run_;
  hops_[source] = 0;
  size_t level_begin = 0;
  for (int depth = 0; level_begin < visited_.size() && keep_going(depth); ++depth) {
    const size_t level_end = visited_.size();
    for (size_t q = level_begin; q < level_end; ++q) {
      const int v = visited_[q];
      for (int e = adjacency_.begin[v]; e < adjacency_.begin[v + 1]; ++e) {
        const int w = adjacency_.neighbor[e];
        if (stamp_[w] == run_) continue;
        stamp_[w] = run_;
        hops_[w] = depth + 1;
        visited_.push_back(w);
      }
    }
    level_begin = level_end;
  }
}

void NearestSourceByHops(const VertexAdjacency& adjacency, const std::vector<int>& sources,
                         std::vector<int>* hops, std::vector<int>* nearest) {
  const int n = adjacency.NumVertices();
  hops->assign(n, HopSearch::kUnreached);
  nearest->assign(n, -1);
  std::vector<int> order;
  order.reserve(n);
  for (int s = 0; s < static_cast<int>(sources.size()); ++s) {
    const int v = sources[s];
    if ((*hops)[v] != 0) order.push_back(v);
    (*hops)[v] = 0;
    (*nearest)[v] = std::max((*nearest)[v], s);
  }
  // Level by level; a vertex's nearest sources are the union of those of its neighbours one
  // level closer, so the highest index propagates as a max.
  for (size_t q = 0; q < order.size(); ++q) {
    const int v = order[q];
    for (int e = adjacency.begin[v]; e < adjacency.begin[v + 1]; ++e) {
      const int w = adjacency.neighbor[e];
      if ((*hops)[w] == HopSearch::kUnreached) {
        (*hops)[w] = (*hops)[v] + 1;
        (*nearest)[w] = (*nearest)[v];
        order.push_back(w);
      } else if ((*hops)[w] == (*hops)[v] + 1) {
        (*nearest)[w] = std::max((*nearest)[w], (*nearest)[v]);
      }
    }
  }
}

void LowerGeodesicDistances(const Mesh& mesh, const VertexAdjacency& adjacency, int source,
                            int source_label, std::vector<double>* distance,
                            std::vector<int>* label) {
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  (*distance)[source] = 0.0;
  (*label)[source] = source_label;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > (*distance)[v]) continue;
    for (int e = adjacency.begin[v]; e < adjacency.begin[v + 1]; ++e) {
      const int w = adjacency.neighbor[e];
      const double dw = d + (mesh.vertices[v] - mesh.vertices[w]).norm();
      if (dw < (*distance)[w]) {
        (*distance)[w] = dw;
        (*label)[w] = source_label;
        queue.emplace(dw, w);
      }
    }
  }
}

std::vector<double> VertexAreas(const Mesh& mesh) {
  std::vector<double> area(mesh.NumVertices(), 0.0);
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const double third = (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).norm() / 6.0;
    for (int c = 0; c < 3; ++c) area[f[c]] += third;
  }
  return area;
}

PointGrid::PointGrid(const std::vector<Eigen::Vector3d>& points, int points_per_cell)
    : points_(points) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : points) box.extend(p);
  if (points.empty()) box.extend(Eigen::Vector3d::Zero());
  const Eigen::Vector3d extent = box.sizes().cwiseMax(1e-9);
  // Cells sized for `points_per_cell` points on average, at most about two million cells.
  const double cells = std::clamp(static_cast<double>(points.size()) / points_per_cell, 1.0, 2e6);
  cell_size_ = std::max(std::cbrt(extent.prod() / cells), extent.maxCoeff() / 128.0);
  origin_ = box.min();
  for (int a = 0; a < 3; ++a)
    dims_[a] = std::max(1, static_cast<int>(std::ceil(extent[a] / cell_size_)));
  const int num_cells = dims_.prod();
  std::vector<int> cell_of(points.size());
  cell_begin_.assign(num_cells + 1, 0);
  for (size_t i = 0; i < points.size(); ++i) {
    cell_of[i] = CellIndex(CellOf(points[i]));
    ++cell_begin_[cell_of[i] + 1];
  }
  for (int c = 0; c < num_cells; ++c) cell_begin_[c + 1] += cell_begin_[c];
  cell_points_.resize(points.size());
  std::vector<int> fill(cell_begin_.begin(), cell_begin_.end() - 1);
  for (size_t i = 0; i < points.size(); ++i) cell_points_[fill[cell_of[i]]++] = static_cast<int>(i);
}

Eigen::Vector3i PointGrid::CellOf(const Eigen::Vector3d& p) const {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a)
    c[a] =
        std::clamp(static_cast<int>(std::floor((p[a] - origin_[a]) / cell_size_)), 0, dims_[a] - 1);
  return c;
}

int PointGrid::Closest(const Eigen::Vector3d& query, const std::function<bool(int)>& accept) const {
  const Eigen::Vector3i center = CellOf(query);
  const int max_ring = dims_.maxCoeff();
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int ring = 0; ring <= max_ring; ++ring) {
    const Eigen::Vector3i lo = (center.array() - ring).max(0).matrix();
    const Eigen::Vector3i hi = (center.array() + ring).min(dims_.array() - 1).matrix();
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        // Inside the ring's faces in y and z only the two x ends belong to this ring.
        const bool interior = std::abs(z - center.z()) < ring && std::abs(y - center.y()) < ring;
        const int step = interior ? 2 * ring : 1;
        for (int x = center.x() - ring; x <= hi.x(); x += std::max(step, 1)) {
          if (x < lo.x()) continue;
          const Eigen::Vector3i c(x, y, z);
          const int cell = CellIndex(c);
          for (int q = cell_begin_[cell]; q < cell_begin_[cell + 1]; ++q) {
            const int i = cell_points_[q];
            const double d2 = (points_[i] - query).squaredNorm();
            if ((d2 < best_d2 || (d2 == best_d2 && i < best)) && accept(i)) {
              best = i;
              best_d2 = d2;
            }
          }
        }
      }
    }
    // Points in rings beyond this one are at least ring * cell_size_ away.
    const double reach = ring * cell_size_;
    if (best >= 0 && best_d2 < reach * reach) break;
  }
  return best;
}

}  // namespace deepcap
