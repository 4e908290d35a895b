#include "losses/frame_state.h"

#include "model/kinematics.h"
#include "render/boundary_vertices.h"

namespace deepcap {

void EulerZYXDerivatives(const double* euler, Eigen::Matrix3d derivatives[3]) {
  const Eigen::Matrix3d rx = RotationX(euler[0]), ry = RotationY(euler[1]), rz = RotationZ(euler[2]);
  // d/da Rx(a) = Rx(a) [e_x]_x, and likewise for y and z.
  Eigen::Matrix3d kx, ky, kz;
  kx << 0, 0, 0, 0, 0, -1, 0, 1, 0;
  ky << 0, 0, 1, 0, 0, 0, -1, 0, 0;
  kz << 0, -1, 0, 1, 0, 0, 0, 0, 0;
  derivatives[0] = rz * ry * rx * kx;
  derivatives[1] = rz * ry * ky * rx;
  derivatives[2] = rz * kz * ry * rx;
}

FrameState::FrameState(const Character& character, const EmbeddedGraph* graph, const Rig& rig)
    : character_(character), graph_(graph), rig_(rig) {
  dofs = character.rest_dofs;
  if (graph_) {
    layer_ = std::make_unique<DeformationLayer>(character, *graph_);
    node_euler.assign(3 * graph_->NumNodes(), 0.0);
    node_translation.assign(3 * graph_->NumNodes(), 0.0);
  }
  const int cameras = rig.Size();
  projected_.resize(cameras);
  vertex_depth_.resize(cameras);
  boundary_.resize(cameras);
  boundary_flags_.resize(cameras);
  coverage_.resize(cameras);
}

void FrameState::PrepareForEvaluation(bool /*evaluate_jacobians*/, bool new_evaluation_point) {
  if (new_evaluation_point || evaluations_ == 0) Update();
}

void FrameState::Update() {
  ++evaluations_;
  ComputeWorldFromJoint(character_.skeleton, dofs.data(), &world_from_joint_);
  const int n = character_.mesh.NumVertices();
  if (layer_) {
    layer_->Evaluate(world_from_joint_, node_euler.data(), node_translation.data(), nullptr, true,
                     &deformed_);
    vertices_in_world_.resize(n);
    for (int i = 0; i < n; ++i) vertices_in_world_[i] = deformed_.vertices[i] + translation;
    landmarks_in_world_.resize(deformed_.landmarks.size());
    for (size_t m = 0; m < deformed_.landmarks.size(); ++m)
      landmarks_in_world_[m] = deformed_.landmarks[m] + translation;
    vertex_skinning_.resize(n);
    vertex_skinning_t_.resize(n);
    for (int i = 0; i < n; ++i) {
      Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
      Eigen::Vector3d st = translation;
      for (int e = graph_->vertex_begin[i]; e < graph_->vertex_begin[i + 1]; ++e) {
        const RigidTransformd& node = deformed_.node_skinning[graph_->vertex_node[e]];
        s += graph_->vertex_weight[e] * node.rotation;
        st += graph_->vertex_weight[e] * node.translation;
      }
      vertex_skinning_[i] = s;
      vertex_skinning_t_[i] = st;
    }
    node_rotation_derivative_.resize(3 * graph_->NumNodes());
    for (int k = 0; k < graph_->NumNodes(); ++k)
      EulerZYXDerivatives(&node_euler[3 * k], &node_rotation_derivative_[3 * k]);
  } else {
    LandmarkPositions(character_.skeleton, character_.landmarks, world_from_joint_, &landmarks_in_world_);
    for (Eigen::Vector3d& p : landmarks_in_world_) p += translation;
  }
  if (!layer_) return;  // boundaries need the deformed mesh

  for (int c = 0; c < rig_.Size(); ++c) {
    const Camera& camera = rig_.cameras[c];
    ProjectPoints(camera, vertices_in_world_, &projected_[c]);
    boundary_[c].clear();
    if (depth_aware_boundary) {
      RasterOutputs what;
      rasterizer_.Render(camera, character_.mesh, vertices_in_world_, what, nullptr, &buffers_);
      vertex_depth_[c].resize(n);
      for (int i = 0; i < n; ++i) vertex_depth_[c][i] = camera.Depth(vertices_in_world_[i]);
      FindVisibleBoundaryVertices(projected_[c], vertex_depth_[c], buffers_.coverage, buffers_.depth,
                                  depth_tolerance_mm, &boundary_[c]);
    } else {
      rasterizer_.RenderCoverage(camera, character_.mesh.faces, projected_[c], &coverage_[c]);
      FindBoundaryVertices(projected_[c], coverage_[c], &boundary_[c]);
    }
    boundary_flags_[c].assign(n, 0);
    for (int i : boundary_[c]) boundary_flags_[c][i] = 1;
  }
}

}  // namespace deepcap
