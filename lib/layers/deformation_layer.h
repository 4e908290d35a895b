// The paper's deformation layer: embedded deformation of the template (Eq. 9) followed by
// skinning of the deformed vertices with the graph nodes' dual-quaternion-skinned pose
// transforms (Eq. 10), then an optional global rigid transform (world_from_model = R_c'^T, t).
//   Y_i = sum_k w_ik (R(A_k)(V_i - G_k) + G_k + T_k)            (Eq. 9)
//   V'_i = sum_k w_ik (R_sk,k Y_i + t_sk,k)                      (Eq. 10)
// R(A_k) is Euler ZYX; (R_sk,k, t_sk,k) is the DQS blend of the bone transforms with the skin
// weights of node k's template vertex. Landmarks follow their attached node with weight 1 (the M
// of Eq. 12). Templated on the scalar; with double and a reused Output it does not allocate.
// Units: mm, radians; A and T are K x 3 arrays (node-major).
#pragma once

#include <vector>

#include "core/dual_quaternion.h"
#include "core/rotation.h"
#include "layers/skinning.h"
#include "model/character.h"
#include "model/embedded_graph.h"

namespace deepcap {

// Keeps a template parameter out of deduction, so nullptr can be passed for optional inputs.
template <typename T>
struct NonDeduced {
  using type = T;
};

template <typename T>
struct DeformationOutput {
  std::vector<Vector3<T>> vertices;   // deformed, posed (world) vertices
  std::vector<Vector3<T>> normals;    // unit area-weighted vertex normals (when requested)
  std::vector<Vector3<T>> landmarks;  // landmarks through their nodes
  std::vector<Vector3<T>> nodes;      // deformed, posed node positions

  // Scratch reused between evaluations.
  std::vector<RigidTransform<T>> bone_transforms;
  std::vector<DualQuaternion<T>> bone_dqs;
  std::vector<RigidTransform<T>> node_skinning;     // (R_sk,k, t_sk,k)
  std::vector<RigidTransform<T>> node_deformation;  // y = R(A_k) x + (G_k + T_k - R(A_k) G_k)
};

class DeformationLayer {
 public:
  // Keeps references to `character` and `graph`; both must outlive the layer.
  DeformationLayer(const Character& character, const EmbeddedGraph& graph);

  int NumNodes() const { return graph_.NumNodes(); }
  int NumVertices() const { return character_.mesh.NumVertices(); }
  const std::vector<RigidTransformd>& rest_joint_from_world() const {
    return rest_joint_from_world_;
  }
  const std::vector<Eigen::Vector3d>& rest_landmarks() const { return rest_landmarks_; }

  // world_from_joint: forward kinematics of the pose. node_euler, node_translation: A and T
  // (3 values per node each; nullptr means zero). world_from_model: applied last (nullptr: none).
  template <typename T>
  void Evaluate(const std::vector<RigidTransform<T>>& world_from_joint,
                const typename NonDeduced<T>::type* node_euler,
                const typename NonDeduced<T>::type* node_translation,
                const typename NonDeduced<RigidTransform<T>>::type* world_from_model,
                bool with_normals, DeformationOutput<T>* out) const;

 private:
  const Character& character_;
  const EmbeddedGraph& graph_;
  std::vector<RigidTransformd> rest_joint_from_world_;
  std::vector<Eigen::Vector3d> rest_landmarks_;  // landmark positions at the rest pose
};

// Area-weighted unit vertex normals of a mesh with the given vertex positions.
template <typename T>
void ComputeVertexNormals(const std::vector<Eigen::Vector3i>& faces,
                          const std::vector<Vector3<T>>& vertices,
                          std::vector<Vector3<T>>* normals) {
  using std::sqrt;
  normals->assign(vertices.size(), Vector3<T>::Zero());
  for (const Eigen::Vector3i& f : faces) {
    const Vector3<T> n = (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
    for (int c = 0; c < 3; ++c) (*normals)[f[c]] += n;
  }
  for (Vector3<T>& n : *normals) {
    const T norm2 = n.squaredNorm();
    if (norm2 > T(0)) n /= sqrt(norm2);
  }
}

template <typename T>
void DeformationLayer::Evaluate(
    const std::vector<RigidTransform<T>>& world_from_joint,
    const typename NonDeduced<T>::type* node_euler,
    const typename NonDeduced<T>::type* node_translation,
    const typename NonDeduced<RigidTransform<T>>::type* world_from_model, bool with_normals,
    DeformationOutput<T>* out) const {
  const Skin& skin = character_.skin;
  const int num_nodes = graph_.NumNodes();
  ComputeBoneTransforms(skin, world_from_joint, rest_joint_from_world_, &out->bone_transforms);
  ComputeBoneDualQuaternions(out->bone_transforms, &out->bone_dqs);

  // Per node: its skinning transform, optionally followed by the global transform, and its
  // embedded deformation as one affine map.
  out->node_skinning.resize(num_nodes);
  out->node_deformation.resize(num_nodes);
  out->nodes.resize(num_nodes);
  for (int k = 0; k < num_nodes; ++k) {
    RigidTransform<T> skinning = BlendDualQuaternions(skin, graph_.node_vertex[k], out->bone_dqs);
    if (world_from_model) skinning = *world_from_model * skinning;
    out->node_skinning[k] = skinning;
    const Vector3<T> g = graph_.node_position[k].cast<T>();
    Vector3<T> t = Vector3<T>::Zero();
    if (node_translation)
      t = Vector3<T>(node_translation[3 * k], node_translation[3 * k + 1],
                     node_translation[3 * k + 2]);
    RigidTransform<T>& d = out->node_deformation[k];
    if (node_euler) {
      d.rotation = EulerZYXToRotationMatrix(node_euler + 3 * k);
    } else {
      d.rotation.setIdentity();
    }
    d.translation = g + t - d.rotation * g;
    out->nodes[k] = skinning * (g + t);
  }

  // Vertices: blend both affine maps with the vertex's node weights.
  const int num_vertices = character_.mesh.NumVertices();
  out->vertices.resize(num_vertices);
  for (int i = 0; i < num_vertices; ++i) {
    Matrix3<T> deform_r = Matrix3<T>::Zero(), skin_r = Matrix3<T>::Zero();
    Vector3<T> deform_t = Vector3<T>::Zero(), skin_t = Vector3<T>::Zero();
    for (int e = graph_.vertex_begin[i]; e < graph_.vertex_begin[i + 1]; ++e) {
      const int k = graph_.vertex_node[e];
      const T w(graph_.vertex_weight[e]);
      deform_r += w * out->node_deformation[k].rotation;
      deform_t += w * out->node_deformation[k].translation;
      skin_r += w * out->node_skinning[k].rotation;
      skin_t += w * out->node_skinning[k].translation;
    }
    const Vector3<T> y = deform_r * character_.mesh.vertices[i].cast<T>() + deform_t;
    out->vertices[i] = skin_r * y + skin_t;
  }

  // Landmarks through their attached node (weight 1).
  const int num_landmarks = static_cast<int>(rest_landmarks_.size());
  out->landmarks.resize(num_landmarks);
  for (int m = 0; m < num_landmarks; ++m) {
    const int k = graph_.landmark_node[m];
    out->landmarks[m] =
        out->node_skinning[k] * (out->node_deformation[k] * rest_landmarks_[m].cast<T>());
  }
  if (with_normals) ComputeVertexNormals(character_.mesh.faces, out->vertices, &out->normals);
}

}  // namespace deepcap
