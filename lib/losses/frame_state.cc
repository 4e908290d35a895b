#include "losses/frame_state.h"

#include <ceres/jet.h>

#include <algorithm>

#include "layers/skinning.h"
#include "model/kinematics.h"

namespace deepcap {

FrameState::FrameState(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
                       const FrameStateOptions& options)
    : character_(character),
      graph_(graph),
      rig_(rig),
      options_(options),
      parameters_(character.skeleton.NumDofs(), graph ? graph->NumNodes() : 0) {
  parameters_.SetDofs(character.rest_dofs);
  if (graph_) layer_ = std::make_unique<DeformationLayer>(character, *graph_);
  ModelNeeds all;
  all.landmarks = true;
  all.surface = all.boundaries = graph_ != nullptr;
  SetNeeds(all);
}

void FrameState::SetNeeds(const ModelNeeds& needs) {
  needs_ = needs;
  needs_.boundaries |= needs_.contour_pulls;
  needs_.surface |= needs_.boundaries || needs_.pose_derivatives;
  if (!graph_) needs_.surface = needs_.boundaries = needs_.contour_pulls = false;
  needs_.pose_derivatives &= graph_ != nullptr;
}

void FrameState::PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) {
  if (new_evaluation_point || evaluations_ == 0) Update();
  if (evaluate_jacobians && needs_.pose_derivatives && !pose_derivatives_current_)
    UpdatePoseDerivatives();
}

void FrameState::UpdatePoseDerivatives() {
  if (!graph_) return;
  using Jet = ceres::Jet<double, 8>;
  const int num_dofs = NumDofs(), num_nodes = graph_->NumNodes();
  const Skin& skin = character_.skin;
  if (!derivative_layout_built_) {
    derivative_columns_ = derivative_dofs_;
    if (derivative_columns_.empty())
      for (int d = 0; d < num_dofs; ++d) derivative_columns_.push_back(d);
    // Per column, the joints its DOF drives with their descendants (parents come before their
    // children), and the nodes whose template vertex a bone on those joints skins.
    const Skeleton& skeleton = character_.skeleton;
    const int columns = static_cast<int>(derivative_columns_.size());
    node_derivative_dofs_.assign(num_nodes, {});
    chunk_nodes_.assign((columns + 7) / 8, {});
    std::vector<bool> moved(skeleton.NumJoints());
    std::vector<int> last_chunk(num_nodes, -1);  // the last chunk a node was listed in
    for (int c = 0; c < columns; ++c) {
      const int d = derivative_columns_[c];
      std::fill(moved.begin(), moved.end(), false);
      for (const DofJoint& dj : skeleton.dofs[d].joints)
        moved[dj.joint] = moved[dj.joint] || dj.weight;
      for (int j = 0; j < skeleton.NumJoints(); ++j)
        if (skeleton.joints[j].parent >= 0 && moved[skeleton.joints[j].parent]) moved[j] = true;
      for (int k = 0; k < num_nodes; ++k) {
        const int v = graph_->node_vertex[k];
        bool moves = false;
        for (int i = skin.vertex_begin[v]; i < skin.vertex_begin[v + 1] && !moves; ++i)
          moves = moved[skin.bone_joint[skin.influence_bone[i]]];
        if (!moves) continue;
        if (last_chunk[k] != c / 8) chunk_nodes_[c / 8].push_back(k);
        last_chunk[k] = c / 8;
        node_derivative_dofs_[k].push_back(d);
      }
    }
    for (std::vector<int>& nodes : chunk_nodes_) std::sort(nodes.begin(), nodes.end());
    node_skinning_jacobian_.resize(num_nodes);
    for (auto& j : node_skinning_jacobian_) j.setZero(12, num_dofs);  // unwritten entries stay 0
    derivative_layout_built_ = true;
  }
  const std::vector<int>& wanted = derivative_columns_;
  std::vector<Jet> dofs_jet(num_dofs);
  std::vector<RigidTransform<Jet>> world_from_joint, bones;
  std::vector<DualQuaternion<Jet>> bone_dqs;
  const RigidTransform<Jet> world_from_model = world_from_model_.Cast<Jet>();
  const double* dofs = parameters_.dofs_block();
  for (size_t first = 0; first < wanted.size(); first += 8) {
    const std::vector<int>& nodes = chunk_nodes_[first / 8];
    if (nodes.empty()) continue;
    for (int d = 0; d < num_dofs; ++d) dofs_jet[d] = Jet(dofs[d]);
    const int chunk = std::min<int>(8, static_cast<int>(wanted.size() - first));
    for (int i = 0; i < chunk; ++i) dofs_jet[wanted[first + i]].v[i] = 1.0;
    ComputeWorldFromJoint(character_.skeleton, dofs_jet.data(), &world_from_joint);
    ComputeBoneTransforms(skin, world_from_joint, layer_->rest_joint_from_world(), &bones);
    ComputeBoneDualQuaternions(bones, &bone_dqs);
    for (int k : nodes) {
      const RigidTransform<Jet> s =
          world_from_model * BlendDualQuaternions(skin, graph_->node_vertex[k], bone_dqs);
      Eigen::Matrix<double, 12, Eigen::Dynamic>& j = node_skinning_jacobian_[k];
      for (int i = 0; i < chunk; ++i) {
        const int d = wanted[first + i];
        for (int c = 0; c < 3; ++c) {
          for (int r = 0; r < 3; ++r) j(r + 3 * c, d) = s.rotation(r, c).v[i];
          j(9 + c, d) = s.translation[c].v[i];
        }
      }
    }
  }
  pose_derivatives_current_ = true;
}

void FrameState::AddNodePointJacobian(int k, double w, const Eigen::Vector3d& y,
                                      Eigen::Matrix<double, 3, Eigen::Dynamic>* jacobian) const {
  const Eigen::Matrix<double, 12, Eigen::Dynamic>& j = node_skinning_jacobian_[k];
  for (int d : node_derivative_dofs_[k]) {  // the others' columns are zero
    for (int r = 0; r < 3; ++r)
      (*jacobian)(r, d) +=
          w * (y[0] * j(r, d) + y[1] * j(r + 3, d) + y[2] * j(r + 6, d) + j(9 + r, d));
  }
}

void FrameState::Update() {
  ++evaluations_;
  pose_derivatives_current_ = false;
  if (!needs_.landmarks && !needs_.surface) return;
  const Eigen::Vector3d t = parameters_.translation();
  ComputeWorldFromJoint(character_.skeleton, parameters_.dofs_block(), &world_from_joint_);
  if (!needs_.surface) {
    LandmarkPositions(character_.skeleton, character_.landmarks, world_from_joint_,
                      &landmarks_in_world_);
    for (Eigen::Vector3d& p : landmarks_in_world_) p = world_from_model_ * p + t;
    return;
  }
  const int n = character_.mesh.NumVertices();
  layer_->Evaluate(world_from_joint_, parameters_.euler_block(0),
                   parameters_.node_translation_block(0), &world_from_model_, true, &deformed_);
  vertices_in_world_.resize(n);
  for (int i = 0; i < n; ++i) vertices_in_world_[i] = deformed_.vertices[i] + t;
  landmarks_in_world_.resize(deformed_.landmarks.size());
  for (size_t m = 0; m < deformed_.landmarks.size(); ++m)
    landmarks_in_world_[m] = deformed_.landmarks[m] + t;
  vertex_skinning_.resize(n);
  vertex_skinning_t_.resize(n);
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    Eigen::Vector3d st = t;
    for (int e = graph_->vertex_begin[i]; e < graph_->vertex_begin[i + 1]; ++e) {
      const RigidTransformd& node = deformed_.node_skinning[graph_->vertex_node[e]];
      s += graph_->vertex_weight[e] * node.rotation;
      st += graph_->vertex_weight[e] * node.translation;
    }
    vertex_skinning_[i] = s;
    vertex_skinning_t_[i] = st;
  }
  if (!needs_.boundaries) return;
  boundaries_.Update(rig_, character_.mesh, vertices_in_world_, options_.boundary);
  if (needs_.contour_pulls && contours_) {
    for (int c = 0; c < rig_.Size(); ++c)
      pulls_.Assign(rig_.Size(), c, rig_.cameras[c], boundaries_.projected(c),
                    boundaries_.boundary(c), (*contours_)[c], options_.data_to_model_radius_px);
  }
}

}  // namespace deepcap
