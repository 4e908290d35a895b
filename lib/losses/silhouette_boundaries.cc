#include "losses/silhouette_boundaries.h"

#include "core/error.h"

namespace deepcap {

void SilhouetteBoundaries::Update(const Rig& rig, const Mesh& mesh,
                                  const std::vector<Eigen::Vector3d>& vertices_in_world,
                                  const BoundaryOptions& options) {
  const int cameras = rig.Size(), n = static_cast<int>(vertices_in_world.size());
  projected_.resize(cameras);
  vertex_depth_.resize(cameras);
  boundary_.resize(cameras);
  flags_.resize(cameras);
  if (!finder_) {
    finder_ = std::make_unique<BoundaryVertexFinder>(mesh.faces);
    finder_mesh_ = &mesh;
  } else if (finder_mesh_ != &mesh) {
    throw Error("SilhouetteBoundaries: expected the mesh of the first update");
  }
  for (int c = 0; c < cameras; ++c) {
    const Camera& camera = rig.cameras[c];
    ProjectPoints(camera, vertices_in_world, &projected_[c]);
    if (options.depth_aware) {
      boundary_[c].clear();
      rasterizer_.Render(camera, mesh, vertices_in_world, RasterOutputs(), nullptr, &buffers_);
      vertex_depth_[c].resize(n);
      for (int i = 0; i < n; ++i) vertex_depth_[c][i] = camera.Depth(vertices_in_world[i]);
      FindVisibleBoundaryVertices(projected_[c], vertex_depth_[c], buffers_.coverage,
                                  buffers_.depth, options.depth_tolerance_mm, &boundary_[c]);
    } else {
      finder_->Find(camera, projected_[c], &boundary_[c]);
    }
    flags_[c].assign(n, 0);
    for (int i : boundary_[c]) flags_[c][i] = 1;
  }
}

}  // namespace deepcap
