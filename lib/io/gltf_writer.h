// Writes a binary glTF 2.0 file (.glb) of a character's performance, for Blender ("glTF 2.0"
// import), three.js, Unity and the like. In metres (glTF's unit), y up as the world is.
//   - The template mesh: positions at the rest pose, vertex normals, texture coordinates (v
//     flipped to glTF's top-left origin) and the diffuse texture embedded (PNG or JPEG bytes as
//     found; other images re-encoded as PNG). glTF has one texcoord per vertex, so template
//     vertices on texture seams are split: glTF vertex i is template vertex i for i < N (with the
//     texcoord of its first face corner), the extra copies follow (GltfVertexLayout).
//   - The skeleton as nodes (io/export_skeleton.h: one node per export joint, named after its
//     skeleton joint), bound at the rest pose with identity rotations; a skin with inverse bind
//     matrices; per vertex at most 4 joints (JOINTS_0/WEIGHTS_0): the largest weights, merged
//     per export joint, renormalised to sum 1 (a vertex without weights follows the root).
//   - One animation: per joint a rotation key per frame (the root also its translation; other
//     joints only when their offset changes), at the given times, linear interpolation.
//   - With surfaces: one morph target per frame holding, in bind space, the residual between the
//     skinned template and that frame's surface, and a weights track that is 1 for the frame's
//     own target and 0 for all others (linear between frames), so a glTF viewer shows exactly the
//     given surface at every frame and blends neighbouring residuals in between. Morph targets
//     are glTF 2.0's only per-vertex animation; the cost is one vertex array per frame.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/rigid_transform.h"
#include "io/export_skeleton.h"
#include "model/mesh.h"
#include "model/skin.h"

namespace deepcap {

// The glTF vertices of a mesh: template vertex and texcoord of each, and the faces over them.
struct GltfVertexLayout {
  std::vector<int> template_vertex;
  std::vector<Eigen::Vector2d> texcoord;  // as stored in the mesh (empty without texcoords)
  std::vector<Eigen::Vector3i> faces;
};
GltfVertexLayout MakeGltfVertexLayout(const Mesh& mesh);

// Per template vertex, at most `max_influences` (export joint, weight) pairs in decreasing
// weight, summing to 1. `max_dropped` (optional) gets the largest weight sum a vertex lost
// (after normalising its full set to 1). Throws Error for a bone whose joint is no export joint.
std::vector<std::vector<std::pair<int, double>>> LimitSkinInfluences(const Skin& skin,
                                                                     const ExportSkeleton& skeleton,
                                                                     int num_vertices,
                                                                     int max_influences,
                                                                     double* max_dropped = nullptr);

struct GltfWriteOptions {
  std::vector<double> times_s;  // one per pose, increasing
  std::vector<int> frame_ids;   // one per pose; names the morph targets "frame_<id:06d>"
  // One world surface (mm, a vertex per template vertex) per pose, or null: skinning only.
  const std::vector<std::vector<Eigen::Vector3d>>* surfaces = nullptr;
  int max_influences = 4;
};

struct GltfWriteReport {
  int vertices = 0;  // glTF vertices
  int joints = 0;
  int frames = 0;
  int morph_targets = 0;
  bool texture = false;
  double max_dropped_weight = 0.0;  // see LimitSkinInfluences
  double max_residual_mm = 0.0;     // the largest morph displacement
  // Largest distance between a given surface and the skinned, morphed template evaluated in
  // double precision (how exactly the residuals were solved).
  double max_surface_error_mm = 0.0;
  std::size_t bytes = 0;
};

// `poses[f]` is ExportSkeleton::Pose of frame f (world mm). Throws Error naming `path` for sizes
// that do not match; writes atomically.
GltfWriteReport WriteGlb(const std::string& path, const Mesh& mesh, const Skin& skin,
                         const ExportSkeleton& skeleton,
                         const std::vector<std::vector<RigidTransformd>>& poses,
                         const GltfWriteOptions& options);

}  // namespace deepcap
