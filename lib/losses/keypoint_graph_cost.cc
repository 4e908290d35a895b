#include "losses/keypoint_graph_cost.h"

#include <ceres/autodiff_cost_function.h>

#include "core/error.h"
#include "core/rotation.h"

namespace deepcap {
namespace {

struct KeypointGraphResidual {
  const FrameState* state;
  const FrameObservations* observations;
  int landmark;
  int node;
  Eigen::Vector3d rest_landmark;
  double weight;
  const double* lambda;

  double Scale(double confidence) const {
    return std::sqrt(weight * *lambda * EffectiveConfidence(confidence));
  }

  template <typename T>
  bool operator()(const T* euler, const T* translation, T* residuals) const {
    const Eigen::Vector3d g = state->graph()->node_position[node];
    const Vector3<T> t(translation[0], translation[1], translation[2]);
    const Vector3<T> y =
        EulerZYXToRotationMatrix(euler) * (rest_landmark - g).cast<T>() + g.cast<T>() + t;
    const RigidTransformd& skinning = state->node_skinning(node);
    const Vector3<T> m =
        skinning.rotation.cast<T>() * y +
        (skinning.translation + state->parameters().translation()).cast<T>();
    for (int c = 0; c < state->rig().Size(); ++c) {
      const Eigen::Vector3d& p = observations->keypoints[c][landmark];
      const double s = Scale(p[2]);
      if (s == 0.0) {
        residuals[2 * c] = residuals[2 * c + 1] = T(0);
        continue;
      }
      const Eigen::Matrix<T, 2, 1> pixel = state->rig().cameras[c].Project(m);
      residuals[2 * c] = T(s) * (pixel[0] - T(p[0]));
      residuals[2 * c + 1] = T(s) * (pixel[1] - T(p[1]));
    }
    return true;
  }
};

// The joint refinement's variant: blocks A_g, T_g, the DOFs and t; analytic Jacobians.
class KeypointGraphPoseCost final : public ceres::CostFunction {
 public:
  explicit KeypointGraphPoseCost(const KeypointGraphResidual& r) : r_(r) {
    set_num_residuals(2 * r.state->rig().Size());
    *mutable_parameter_block_sizes() = {3, 3, r.state->NumDofs(), 3};
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const FrameState& state = *r_.state;
    const Eigen::Vector3d g = state.graph()->node_position[r_.node];
    const Eigen::Vector3d local = r_.rest_landmark - g;
    const Eigen::Vector3d y = EulerZYXToRotationMatrix(parameters[0]) * local + g +
                              Eigen::Map<const Eigen::Vector3d>(parameters[1]);
    const RigidTransformd& skinning = state.node_skinning(r_.node);
    const Eigen::Vector3d m = skinning.rotation * y + skinning.translation +
                              Eigen::Map<const Eigen::Vector3d>(parameters[3]);
    const int num_dofs = state.NumDofs(), rows = num_residuals();
    Eigen::Matrix<double, Eigen::Dynamic, 3> dr_dm = Eigen::MatrixXd::Zero(rows, 3);
    for (int c = 0; c < state.rig().Size(); ++c) {
      const Eigen::Vector3d& p = r_.observations->keypoints[c][r_.landmark];
      const double s = r_.Scale(p[2]);
      residuals[2 * c] = residuals[2 * c + 1] = 0.0;
      if (s == 0.0) continue;
      const Camera& camera = state.rig().cameras[c];
      const Eigen::Vector2d pixel = camera.Project(m);
      residuals[2 * c] = s * (pixel[0] - p[0]);
      residuals[2 * c + 1] = s * (pixel[1] - p[1]);
      if (jacobians) dr_dm.middleRows<2>(2 * c) = s * camera.ProjectJacobian(m);
    }
    if (!jacobians) return true;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    if (jacobians[0]) {
      Eigen::Matrix3d derivatives[3], dy_da;
      EulerZYXDerivatives(parameters[0], derivatives);
      for (int a = 0; a < 3; ++a) dy_da.col(a) = derivatives[a] * local;
      Eigen::Map<RowMajor>(jacobians[0], rows, 3) = dr_dm * skinning.rotation * dy_da;
    }
    if (jacobians[1]) Eigen::Map<RowMajor>(jacobians[1], rows, 3) = dr_dm * skinning.rotation;
    if (jacobians[2]) {
      Eigen::Matrix<double, 3, Eigen::Dynamic> dm_ddofs = Eigen::MatrixXd::Zero(3, num_dofs);
      state.AddNodePointJacobian(r_.node, 1.0, y, &dm_ddofs);
      Eigen::Map<RowMajor>(jacobians[2], rows, num_dofs) = dr_dm * dm_ddofs;
    }
    if (jacobians[3]) Eigen::Map<RowMajor>(jacobians[3], rows, 3) = dr_dm;
    return true;
  }

 private:
  const KeypointGraphResidual r_;
};

}  // namespace

std::unique_ptr<ceres::CostFunction> MakeKeypointGraphCost(const FrameState& state,
                                                           const FrameObservations& observations,
                                                           int landmark, double weight,
                                                           const double* lambda, bool with_pose) {
  const EmbeddedGraph* graph = state.graph();
  if (!graph) throw Error("keypoint graph cost: needs an embedded graph");
  if (landmark < 0 || landmark >= static_cast<int>(graph->landmark_node.size()))
    throw Error("keypoint graph cost: landmark " + std::to_string(landmark) + " has no graph node");
  if (static_cast<int>(observations.keypoints.size()) != state.rig().Size())
    throw Error("keypoint graph cost: expected detections for every camera");
  KeypointGraphResidual residual;
  residual.state = &state;
  residual.observations = &observations;
  residual.landmark = landmark;
  residual.node = graph->landmark_node[landmark];
  residual.rest_landmark = LandmarkRestPositions(state.character())[landmark];
  residual.weight = weight;
  residual.lambda = lambda;
  if (with_pose) return std::make_unique<KeypointGraphPoseCost>(residual);
  return std::make_unique<ceres::AutoDiffCostFunction<KeypointGraphResidual, ceres::DYNAMIC, 3, 3>>(
      new KeypointGraphResidual(residual), 2 * state.rig().Size());
}

}  // namespace deepcap
