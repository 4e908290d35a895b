#include "losses/keypoint_graph_cost.h"

#include "core/error.h"
#include "core/rotation.h"

namespace deepcap {
namespace {

struct Scratch {
  Eigen::Matrix<double, Eigen::Dynamic, 3> dr_dm;
  Eigen::Matrix<double, 3, Eigen::Dynamic> dm_ddofs;
};

Scratch& GetScratch() {
  thread_local Scratch scratch;
  return scratch;
}

// Blocks A_g, T_g and, with the pose, the DOFs and t. Analytic Jacobians, per-thread scratch
// (no allocation once warm).
class KeypointGraphCost final : public ceres::CostFunction {
 public:
  KeypointGraphCost(const FrameState& state, const FrameObservations& observations, int landmark,
                    double weight, const double* lambda, bool with_pose)
      : state_(state),
        observations_(observations),
        landmark_(landmark),
        node_(state.graph()->landmark_node[landmark]),
        local_(LandmarkRestPositions(state.character())[landmark] -
               state.graph()->node_position[node_]),
        weight_(weight),
        lambda_(lambda),
        with_pose_(with_pose) {
    set_num_residuals(2 * state.rig().Size());
    *mutable_parameter_block_sizes() = {3, 3};
    if (with_pose) *mutable_parameter_block_sizes() = {3, 3, state.NumDofs(), 3};
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    // M = S_g (R(A_g) local + G_g + T_g) + s_g + t.
    const Eigen::Vector3d y = EulerZYXToRotationMatrix(parameters[0]) * local_ +
                              state_.graph()->node_position[node_] +
                              Eigen::Map<const Eigen::Vector3d>(parameters[1]);
    const RigidTransformd& skinning = state_.node_skinning(node_);
    const Eigen::Vector3d t =
        with_pose_ ? Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(parameters[3]))
                   : Eigen::Vector3d(state_.parameters().translation());
    const Eigen::Vector3d m = skinning.rotation * y + skinning.translation + t;
    const int rows = num_residuals();
    Eigen::Matrix<double, Eigen::Dynamic, 3>& dr_dm = GetScratch().dr_dm;
    if (jacobians) {
      if (dr_dm.rows() != rows) dr_dm.resize(rows, 3);
      dr_dm.setZero();
    }
    for (int c = 0; c < state_.rig().Size(); ++c) {
      const Eigen::Vector3d& p = observations_.keypoints[c][landmark_];
      const double s = std::sqrt(weight_ * *lambda_ * EffectiveConfidence(p[2]));
      residuals[2 * c] = residuals[2 * c + 1] = 0.0;
      if (s == 0.0) continue;
      const Camera& camera = state_.rig().cameras[c];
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
      for (int a = 0; a < 3; ++a) dy_da.col(a) = derivatives[a] * local_;
      const Eigen::Matrix3d dm_da = skinning.rotation * dy_da;
      Eigen::Map<RowMajor>(jacobians[0], rows, 3).noalias() = dr_dm * dm_da;
    }
    if (jacobians[1])
      Eigen::Map<RowMajor>(jacobians[1], rows, 3).noalias() = dr_dm * skinning.rotation;
    if (!with_pose_) return true;
    if (jacobians[2]) {
      Eigen::Matrix<double, 3, Eigen::Dynamic>& dm_ddofs = GetScratch().dm_ddofs;
      if (dm_ddofs.cols() != state_.NumDofs()) dm_ddofs.resize(3, state_.NumDofs());
      dm_ddofs.setZero();
      state_.AddNodePointJacobian(node_, 1.0, y, &dm_ddofs);
      Eigen::Map<RowMajor>(jacobians[2], rows, state_.NumDofs()).noalias() = dr_dm * dm_ddofs;
    }
    if (jacobians[3]) Eigen::Map<RowMajor>(jacobians[3], rows, 3) = dr_dm;
    return true;
  }

 private:
  const FrameState& state_;
  const FrameObservations& observations_;
  const int landmark_, node_;
  const Eigen::Vector3d local_;  // L^ - G_g
  const double weight_;
  const double* lambda_;
  const bool with_pose_;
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
  return std::make_unique<KeypointGraphCost>(state, observations, landmark, weight, lambda,
                                             with_pose);
}

}  // namespace deepcap
