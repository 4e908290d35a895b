#include "losses/frame_state.h"

#include <algorithm>

#include <ceres/jet.h>

#include "layers/skinning.h"
#include "model/kinematics.h"
#include "render/boundary_vertices.h"

namespace deepcap {

void EulerZYXDerivatives(const double* euler, Eigen::Matrix3d derivatives[3]) {
  const Eigen::Matrix3d rx = RotationX(euler[0]), ry = RotationY(euler[1]),
                        rz = RotationZ(euler[2]);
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

void FrameState::PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) {
  if (new_evaluation_point || evaluations_ == 0) Update();
  if (evaluate_jacobians && pose_derivatives && !pose_derivatives_current_) UpdatePoseDerivatives();
}

void FrameState::UpdatePoseDerivatives() {
  if (!graph_) return;
  using Jet = ceres::Jet<double, 8>;
  const int num_dofs = static_cast<int>(dofs.size()), num_nodes = graph_->NumNodes();
  std::vector<int> all;
  if (derivative_dofs.empty()) {
    for (int d = 0; d < num_dofs; ++d) all.push_back(d);
  }
  const std::vector<int>& wanted = derivative_dofs.empty() ? all : derivative_dofs;
  node_skinning_jacobian_.resize(num_nodes);
  for (auto& j : node_skinning_jacobian_) j.setZero(12, num_dofs);
  std::vector<Jet> dofs_jet(num_dofs);
  std::vector<RigidTransform<Jet>> world_from_joint, bones;
  std::vector<DualQuaternion<Jet>> bone_dqs;
  const Skin& skin = character_.skin;
  for (size_t first = 0; first < wanted.size(); first += 8) {
    for (int d = 0; d < num_dofs; ++d) dofs_jet[d] = Jet(dofs[d]);
    const int chunk = std::min<int>(8, static_cast<int>(wanted.size() - first));
    for (int i = 0; i < chunk; ++i) dofs_jet[wanted[first + i]].v[i] = 1.0;
    ComputeWorldFromJoint(character_.skeleton, dofs_jet.data(), &world_from_joint);
    ComputeBoneTransforms(skin, world_from_joint, layer_->rest_joint_from_world(), &bones);
    ComputeBoneDualQuaternions(bones, &bone_dqs);
    for (int k = 0; k < num_nodes; ++k) {
      const RigidTransform<Jet> s = BlendDualQuaternions(skin, graph_->node_vertex[k], bone_dqs);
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
  for (int r = 0; r < 3; ++r) {
    jacobian->row(r) +=
        w * (y[0] * j.row(r) + y[1] * j.row(r + 3) + y[2] * j.row(r + 6) + j.row(9 + r));
  }
}

void FrameState::Update() {
  ++evaluations_;
  pose_derivatives_current_ = false;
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
    LandmarkPositions(character_.skeleton, character_.landmarks, world_from_joint_,
                      &landmarks_in_world_);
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
      FindVisibleBoundaryVertices(projected_[c], vertex_depth_[c], buffers_.coverage,
                                  buffers_.depth, depth_tolerance_mm, &boundary_[c]);
    } else {
      rasterizer_.RenderCoverage(camera, character_.mesh.faces, projected_[c], &coverage_[c]);
      FindBoundaryVertices(projected_[c], coverage_[c], &boundary_[c]);
    }
    boundary_flags_[c].assign(n, 0);
    for (int i : boundary_[c]) boundary_flags_[c][i] = 1;
    if (contours) AssignContourPixels(c);
  }
}

const FrameState::ContourPull* FrameState::Pull(int camera, int vertex) const {
  if (!contours || pulls_.empty()) return nullptr;
  const ContourPull& pull = pulls_[camera][vertex];
  return pull.count > 0 ? &pull : nullptr;
}

void FrameState::AssignContourPixels(int camera) {
  pulls_.resize(rig_.Size());
  std::vector<ContourPull>& pulls = pulls_[camera];
  pulls.assign(character_.mesh.NumVertices(), ContourPull());
  // Bucket the boundary vertices' projections in cells of the pull radius.
  const double radius = data_to_model_radius_px;
  const Camera& cam = rig_.cameras[camera];
  const int cols = static_cast<int>(cam.width / radius) + 1,
            rows = static_cast<int>(cam.height / radius) + 1;
  std::vector<std::vector<int>> cells(cols * rows);
  auto cell_of = [&](const Eigen::Vector2d& p, int* cx, int* cy) {
    *cx = std::clamp(static_cast<int>(p.x() / radius), 0, cols - 1);
    *cy = std::clamp(static_cast<int>(p.y() / radius), 0, rows - 1);
  };
  for (int i : boundary_[camera]) {
    int cx, cy;
    cell_of(projected_[camera][i], &cx, &cy);
    cells[cy * cols + cx].push_back(i);
  }
  for (const Eigen::Vector2d& p : (*contours)[camera]) {
    int cx, cy, best = -1;
    double best_d2 = radius * radius;
    cell_of(p, &cx, &cy);
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, rows - 1); ++y) {
      for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, cols - 1); ++x) {
        for (int i : cells[y * cols + x]) {
          const double d2 = (projected_[camera][i] - p).squaredNorm();
          if (d2 <= best_d2) best_d2 = d2, best = i;
        }
      }
    }
    if (best < 0) continue;
    ContourPull& pull = pulls[best];
    // Welford's update of the mean and the spread.
    ++pull.count;
    const Eigen::Vector2d delta = p - pull.mean;
    pull.mean += delta / pull.count;
    pull.spread += delta.dot(p - pull.mean);
  }
}

}  // namespace deepcap

namespace deepcap {

std::vector<Eigen::Vector2d> MaskContourPixels(const cv::Mat& mask) {
  std::vector<Eigen::Vector2d> contour;
  for (int y = 0; y < mask.rows; ++y) {
    const unsigned char* row = mask.ptr<unsigned char>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (!row[x]) continue;
      const bool edge = x == 0 || y == 0 || x == mask.cols - 1 || y == mask.rows - 1 ||
                        !row[x - 1] || !row[x + 1] || !mask.ptr<unsigned char>(y - 1)[x] ||
                        !mask.ptr<unsigned char>(y + 1)[x];
      if (edge) contour.emplace_back(x, y);
    }
  }
  return contour;
}

}  // namespace deepcap
