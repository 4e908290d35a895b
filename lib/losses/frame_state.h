// The parameters of one frame and the model evaluated at them, shared by all cost functors of
// the frame. As a ceres::EvaluationCallback it re-evaluates the deformed, posed mesh, its
// projections and the boundary vertex sets B_c at every new evaluation point, so the silhouette
// term never works with boundaries frozen at the start.
//   vertices_in_world = DeformationLayer(FK(dofs), A, T) + t
// Parameter blocks (Ceres points at this object's storage): dofs (D), t (3), and per node k
// A_k = node_euler[3k..3k+2] (Euler ZYX, rad) and T_k = node_translation[3k..3k+2] (mm).
#pragma once

#include <ceres/evaluation_callback.h>

#include <opencv2/core.hpp>
#include <vector>

#include "layers/deformation_layer.h"
#include "losses/observations.h"
#include "model/camera.h"
#include "model/character.h"
#include "model/embedded_graph.h"
#include "render/rasterizer.h"

namespace deepcap {

class FrameState final : public ceres::EvaluationCallback {
 public:
  // All references must outlive the state. `graph` may be null (pose-only frames).
  FrameState(const Character& character, const EmbeddedGraph* graph, const Rig& rig);

  // Parameter storage. Ceres parameter blocks point into these: write values into them, never
  // assign a vector of another size or move one in (that would move the storage).
  Eigen::VectorXd dofs;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  std::vector<double> node_euler;
  std::vector<double> node_translation;

  bool depth_aware_boundary = false;  // drop boundary vertices hidden by other surfaces
  // Data-to-model silhouette term (the original's, not in the paper): each contour pixel of the
  // mask pulls the closest boundary vertex within this radius (px); set `contours` first.
  const std::vector<std::vector<Eigen::Vector2d>>* contours = nullptr;
  double data_to_model_radius_px = 30.0;
  double depth_tolerance_mm = 20.0;

  // Joint refinement: also provide the derivatives of every node's skinning transform with
  // respect to the DOFs listed in `derivative_dofs` (all DOFs when empty; the others get zero),
  // evaluated whenever Ceres asks for Jacobians at a new point.
  bool pose_derivatives = false;
  std::vector<int> derivative_dofs;

  // Re-evaluates the model at the current parameters.
  void Update();
  // Re-evaluates the node skinning derivatives at the current DOFs (forward-mode Jets through
  // the forward kinematics and the dual-quaternion blend).
  void UpdatePoseDerivatives();
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override;

  const Character& character() const { return character_; }
  const EmbeddedGraph* graph() const { return graph_; }
  const Rig& rig() const { return rig_; }
  int NumNodes() const { return graph_ ? graph_->NumNodes() : 0; }

  // Evaluated model (valid after Update()).
  const std::vector<Eigen::Vector3d>& vertices_in_world() const { return vertices_in_world_; }
  const std::vector<Eigen::Vector3d>& normals_in_world() const { return deformed_.normals; }
  const std::vector<Eigen::Vector3d>& landmarks_in_world() const { return landmarks_in_world_; }
  const std::vector<Eigen::Vector2d>& projected(int camera) const { return projected_[camera]; }
  bool IsBoundary(int camera, int vertex) const { return boundary_flags_[camera][vertex] != 0; }
  const std::vector<int>& boundary(int camera) const { return boundary_[camera]; }
  // Node skinning transform (R_sk,k, t_sk,k) of the current pose, t not included.
  const RigidTransformd& node_skinning(int k) const { return deformed_.node_skinning[k]; }
  // sum_k w_ik R_sk,k: the vertex's blended skinning rotation (its Jacobian factor).
  const Eigen::Matrix3d& vertex_skinning_rotation(int i) const { return vertex_skinning_[i]; }
  // sum_k w_ik t_sk,k + t: with the rotation above, V_i = S_i Y_i + s_i (Eq. 10, then t).
  const Eigen::Vector3d& vertex_skinning_translation(int i) const { return vertex_skinning_t_[i]; }
  // J += w (dR_sk,k/d dofs * y + dt_sk,k/d dofs), J 3 x NumDofs: how the point y, carried by
  // node k's skinning transform with weight w, moves with the DOFs (after UpdatePoseDerivatives).
  void AddNodePointJacobian(int k, double w, const Eigen::Vector3d& y,
                            Eigen::Matrix<double, 3, Eigen::Dynamic>* jacobian) const;
  // dR(A_k)/dA_k[c] for c = 0, 1, 2.
  const Eigen::Matrix3d& node_rotation_derivative(int k, int c) const {
    return node_rotation_derivative_[3 * k + c];
  }
  int evaluations() const { return evaluations_; }

  // Contour pixels pulling vertex i in camera c: their count, mean and the spread
  // sum ||p - mean||^2 (so sum_p ||p - x||^2 = count ||x - mean||^2 + spread).
  struct ContourPull {
    int count = 0;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    double spread = 0.0;
  };
  const ContourPull* Pull(int camera, int vertex) const;

 private:
  const Character& character_;
  const EmbeddedGraph* graph_;
  const Rig& rig_;
  std::unique_ptr<DeformationLayer> layer_;
  std::vector<RigidTransformd> world_from_joint_;
  DeformationOutput<double> deformed_;
  std::vector<Eigen::Vector3d> vertices_in_world_;
  std::vector<Eigen::Vector3d> landmarks_in_world_;
  std::vector<Eigen::Matrix3d> vertex_skinning_;
  std::vector<Eigen::Vector3d> vertex_skinning_t_;
  std::vector<Eigen::Matrix3d> node_rotation_derivative_;
  // Per node, 12 x NumDofs: rows 0-8 dR_sk,k (column-major), rows 9-11 dt_sk,k.
  std::vector<Eigen::Matrix<double, 12, Eigen::Dynamic>> node_skinning_jacobian_;
  bool pose_derivatives_current_ = false;
  std::vector<std::vector<Eigen::Vector2d>> projected_;
  std::vector<std::vector<double>> vertex_depth_;
  std::vector<std::vector<int>> boundary_;
  std::vector<std::vector<unsigned char>> boundary_flags_;
  std::vector<cv::Mat> coverage_;
  std::vector<std::vector<ContourPull>> pulls_;  // [camera][vertex], when contours are set
  void AssignContourPixels(int camera);
  Rasterizer rasterizer_;
  RasterBuffers buffers_;
  int evaluations_ = 0;
};

// dR/da, dR/db, dR/dc of R = Rz(c) Ry(b) Rx(a).
void EulerZYXDerivatives(const double* euler, Eigen::Matrix3d derivatives[3]);

}  // namespace deepcap
