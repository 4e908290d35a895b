// The model of one frame evaluated at its parameters, shared by all cost functors of the frame.
// As a ceres::EvaluationCallback it re-evaluates, at every new evaluation point, only what the
// frame's terms need (ModelNeeds):
//   surface:     vertices_in_world = world_from_model * DeformationLayer(FK(dofs), A, T) + t,
//                with normals, landmarks through their nodes and the per-vertex skinning;
//   boundaries:  the projections and boundary vertex sets B_c in every camera;
//   contour pulls: the data-to-model assignment of the masks' contour pixels;
//   pose derivatives: the node skinning transforms' derivatives w.r.t. the DOFs (refinement).
// Without a graph only the landmarks (FK + t) are evaluated. The parameters live in a
// FrameParameters owned by the state.
#pragma once

#include <ceres/evaluation_callback.h>

#include <memory>
#include <vector>

#include "layers/deformation_layer.h"
#include "losses/contour_pulls.h"
#include "losses/frame_parameters.h"
#include "losses/silhouette_boundaries.h"
#include "model/camera.h"
#include "model/character.h"
#include "model/embedded_graph.h"

namespace deepcap {

struct ModelNeeds {
  bool landmarks = false;         // landmarks_in_world
  bool surface = false;           // vertices, normals, skinning (needs a graph)
  bool boundaries = false;        // projections and B_c (implies surface)
  bool contour_pulls = false;     // needs SetContours (implies boundaries)
  bool pose_derivatives = false;  // node skinning derivatives when Jacobians are asked for

  ModelNeeds& operator|=(const ModelNeeds& other) {
    landmarks |= other.landmarks;
    surface |= other.surface;
    boundaries |= other.boundaries;
    contour_pulls |= other.contour_pulls;
    pose_derivatives |= other.pose_derivatives;
    return *this;
  }
};

struct FrameStateOptions {
  BoundaryOptions boundary;
  double data_to_model_radius_px = 30.0;  // contour pixels pull boundary vertices this close
};

class FrameState final : public ceres::EvaluationCallback {
 public:
  // All references must outlive the state. `graph` may be null (pose-only frames). By default
  // the state evaluates everything its graph allows (landmarks; with a graph the surface and
  // the boundary sets); SetNeeds narrows that.
  FrameState(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
             const FrameStateOptions& options = {});

  FrameParameters& parameters() { return parameters_; }
  const FrameParameters& parameters() const { return parameters_; }

  void SetNeeds(const ModelNeeds& needs);
  const ModelNeeds& needs() const { return needs_; }
  // The masks' contour pixels per camera for the contour pulls (must outlive the state's use).
  void SetContours(const std::vector<std::vector<Eigen::Vector2d>>* contours) {
    contours_ = contours;
  }
  void SetWorldFromModel(const RigidTransformd& world_from_model) {
    world_from_model_ = world_from_model;
  }
  const RigidTransformd& world_from_model() const { return world_from_model_; }
  // The DOFs whose pose derivatives are computed (all when empty; the others get zero).
  void SetDerivativeDofs(const std::vector<int>& dofs) {
    derivative_dofs_ = dofs;
    derivative_layout_built_ = false;
  }

  // Re-evaluates the model at the current parameters.
  void Update();
  // Re-evaluates the node skinning derivatives at the current DOFs (forward-mode Jets through
  // the forward kinematics and the dual-quaternion blend).
  void UpdatePoseDerivatives();
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override;

  const Character& character() const { return character_; }
  const EmbeddedGraph* graph() const { return graph_; }
  const Rig& rig() const { return rig_; }
  const FrameStateOptions& options() const { return options_; }
  int NumNodes() const { return graph_ ? graph_->NumNodes() : 0; }
  int NumDofs() const { return parameters_.NumDofs(); }

  // Evaluated model (valid after Update()).
  const std::vector<Eigen::Vector3d>& vertices_in_world() const { return vertices_in_world_; }
  const std::vector<Eigen::Vector3d>& normals_in_world() const { return deformed_.normals; }
  const std::vector<Eigen::Vector3d>& landmarks_in_world() const { return landmarks_in_world_; }
  const std::vector<Eigen::Vector2d>& projected(int camera) const {
    return boundaries_.projected(camera);
  }
  bool IsBoundary(int camera, int vertex) const { return boundaries_.IsBoundary(camera, vertex); }
  const std::vector<int>& boundary(int camera) const { return boundaries_.boundary(camera); }
  const ContourPull* Pull(int camera, int vertex) const {
    return contours_ ? pulls_.Pull(camera, vertex) : nullptr;
  }
  bool has_contours() const { return contours_ != nullptr; }
  // Node skinning transform (R_sk,k, t_sk,k) of the current pose in the world (world_from_model
  // applied), t not included.
  const RigidTransformd& node_skinning(int k) const { return deformed_.node_skinning[k]; }
  // sum_k w_ik R_sk,k: the vertex's blended skinning rotation (its Jacobian factor).
  const Eigen::Matrix3d& vertex_skinning_rotation(int i) const { return vertex_skinning_[i]; }
  // sum_k w_ik t_sk,k + t: with the rotation above, V_i = S_i Y_i + s_i (Eq. 10, then t).
  const Eigen::Vector3d& vertex_skinning_translation(int i) const { return vertex_skinning_t_[i]; }
  // J += w (dR_sk,k/d dofs * y + dt_sk,k/d dofs), J 3 x NumDofs: how the point y, carried by
  // node k's skinning transform with weight w, moves with the DOFs (after UpdatePoseDerivatives).
  void AddNodePointJacobian(int k, double w, const Eigen::Vector3d& y,
                            Eigen::Matrix<double, 3, Eigen::Dynamic>* jacobian) const;
  int evaluations() const { return evaluations_; }

 private:
  const Character& character_;
  const EmbeddedGraph* graph_;
  const Rig& rig_;
  const FrameStateOptions options_;
  FrameParameters parameters_;
  ModelNeeds needs_;
  RigidTransformd world_from_model_;
  const std::vector<std::vector<Eigen::Vector2d>>* contours_ = nullptr;
  std::vector<int> derivative_dofs_;
  std::unique_ptr<DeformationLayer> layer_;
  std::vector<RigidTransformd> world_from_joint_;
  DeformationOutput<double> deformed_;
  std::vector<Eigen::Vector3d> vertices_in_world_, landmarks_in_world_;
  std::vector<Eigen::Matrix3d> vertex_skinning_;
  std::vector<Eigen::Vector3d> vertex_skinning_t_;
  // Per node, 12 x NumDofs: rows 0-8 dR_sk,k (column-major), rows 9-11 dt_sk,k.
  std::vector<Eigen::Matrix<double, 12, Eigen::Dynamic>> node_skinning_jacobian_;
  // The DOFs whose derivatives are computed; per node, those of them its skinning depends on;
  // per chunk of 8 of them (one Jet pass), the nodes they move. A hand DOF moves few nodes and a
  // node depends on few DOFs: the other derivatives stay zero, never computed or read. Built by
  // the first UpdatePoseDerivatives after SetDerivativeDofs.
  std::vector<int> derivative_columns_;
  std::vector<std::vector<int>> node_derivative_dofs_, chunk_nodes_;
  bool derivative_layout_built_ = false;
  bool pose_derivatives_current_ = false;
  SilhouetteBoundaries boundaries_;
  ContourPulls pulls_;
  int evaluations_ = 0;
};

}  // namespace deepcap
