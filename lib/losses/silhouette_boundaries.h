// Per camera, the projections of the posed mesh and its boundary vertex sets B_c (DESIGN.md
// 4.3), recomputed at every evaluation point so the silhouette term never works with boundaries
// frozen at the start. Buffers are reused (no allocation once sized).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "model/camera.h"
#include "model/mesh.h"
#include "render/boundary_vertices.h"
#include "render/rasterizer.h"

namespace deepcap {

struct BoundaryOptions {
  bool depth_aware = false;  // drop boundary vertices hidden by other surfaces
  double depth_tolerance_mm = 20.0;
};

class SilhouetteBoundaries final {
 public:
  // Projects `vertices_in_world` into every camera of `rig` and finds B_c (the same mesh every
  // time: the boundary finder is built for its faces at the first call).
  void Update(const Rig& rig, const Mesh& mesh,
              const std::vector<Eigen::Vector3d>& vertices_in_world,
              const BoundaryOptions& options);

  const std::vector<Eigen::Vector2d>& projected(int camera) const { return projected_[camera]; }
  const std::vector<int>& boundary(int camera) const { return boundary_[camera]; }
  bool IsBoundary(int camera, int vertex) const { return flags_[camera][vertex] != 0; }

 private:
  std::vector<std::vector<Eigen::Vector2d>> projected_;
  std::vector<std::vector<double>> vertex_depth_;
  std::vector<std::vector<int>> boundary_;
  std::vector<std::vector<unsigned char>> flags_;
  std::unique_ptr<BoundaryVertexFinder> finder_;  // for the first mesh seen
  const Mesh* finder_mesh_ = nullptr;
  Rasterizer rasterizer_;
  RasterBuffers buffers_;
};

}  // namespace deepcap
