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
  double sqrt_weight;

  template <typename T>
  bool operator()(const T* euler, const T* translation, T* residuals) const {
    const Eigen::Vector3d g = state->graph()->node_position[node];
    const Vector3<T> t(translation[0], translation[1], translation[2]);
    const Vector3<T> y =
        EulerZYXToRotationMatrix(euler) * (rest_landmark - g).cast<T>() + g.cast<T>() + t;
    const RigidTransformd& skinning = state->node_skinning(node);
    const Vector3<T> m =
        skinning.rotation.cast<T>() * y + (skinning.translation + state->translation).cast<T>();
    for (int c = 0; c < state->rig().Size(); ++c) {
      const Eigen::Vector3d& p = observations->keypoints[c][landmark];
      const double s = sqrt_weight * std::sqrt(EffectiveConfidence(p[2]));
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

}  // namespace

std::unique_ptr<ceres::CostFunction> MakeKeypointGraphCost(const FrameState& state,
                                                           const FrameObservations& observations,
                                                           int landmark, double weight,
                                                           double lambda) {
  const EmbeddedGraph* graph = state.graph();
  if (!graph) throw Error("keypoint graph cost: needs an embedded graph");
  if (landmark < 0 || landmark >= static_cast<int>(graph->landmark_node.size()))
    throw Error("keypoint graph cost: landmark " + std::to_string(landmark) + " has no graph node");
  if (static_cast<int>(observations.keypoints.size()) != state.rig().Size())
    throw Error("keypoint graph cost: expected detections for every camera");
  auto* residual = new KeypointGraphResidual;
  residual->state = &state;
  residual->observations = &observations;
  residual->landmark = landmark;
  residual->node = graph->landmark_node[landmark];
  residual->rest_landmark = LandmarkRestPositions(state.character())[landmark];
  residual->sqrt_weight = std::sqrt(weight * lambda);
  return std::make_unique<ceres::AutoDiffCostFunction<KeypointGraphResidual, ceres::DYNAMIC, 3, 3>>(
      residual, 2 * state.rig().Size());
}

}  // namespace deepcap
