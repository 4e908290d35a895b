#include "losses/keypoint_graph_term.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "losses/keypoint_graph_cost.h"

namespace deepcap {

unsigned KeypointGraphTerm::parameter_groups() const {
  return kDeformationGroups | (options_.couple_pose ? kPoseGroups : 0u);
}

ModelNeeds KeypointGraphTerm::needs() const {
  ModelNeeds needs;
  needs.surface = true;  // the node skinning transforms
  needs.pose_derivatives = options_.couple_pose;
  return needs;
}

void KeypointGraphTerm::AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) {
  if (!context.graph) throw Error("keypoint graph term: needs an embedded graph");
  const int landmarks = context.character.landmarks.Size();
  if (options_.landmark_weights.empty()) options_.landmark_weights.assign(landmarks, 1.0);
  if (static_cast<int>(options_.landmark_weights.size()) != landmarks)
    throw Error("keypoint graph term: expected " + std::to_string(landmarks) +
                " landmark weights, found " + std::to_string(options_.landmark_weights.size()));
  cameras_ = context.rig.Size();
  ObservationsChanged(context.observations);
  FrameParameters& parameters = context.state.parameters();
  for (int m = 0; m < landmarks; ++m) {
    const int g = context.graph->landmark_node[m];
    std::vector<double*> blocks = {parameters.euler_block(g), parameters.node_translation_block(g)};
    if (options_.couple_pose)
      blocks.insert(blocks.end(), {parameters.dofs_block(), parameters.translation_block()});
    sink->Add(MakeKeypointGraphCost(context.state, context.observations, m, options_.weight,
                                    &options_.landmark_weights[m], options_.couple_pose),
              nullptr, blocks);
  }
}

void KeypointGraphTerm::ObservationsChanged(const FrameObservations& observations) {
  const size_t landmarks = options_.landmark_weights.size();
  bool ok = static_cast<int>(observations.keypoints.size()) == cameras_;
  for (size_t c = 0; ok && c < observations.keypoints.size(); ++c)
    ok = observations.keypoints[c].size() == landmarks;
  if (!ok) {
    throw Error("keypoint graph term: expected " + std::to_string(landmarks) +
                " detections for each of " + std::to_string(cameras_) + " cameras");
  }
}

void KeypointGraphTerm::SetLandmarkWeights(const std::vector<double>& lambda) {
  if (!options_.landmark_weights.empty() && lambda.size() != options_.landmark_weights.size())
    throw Error("keypoint graph term: expected " +
                std::to_string(options_.landmark_weights.size()) + " landmark weights, found " +
                std::to_string(lambda.size()));
  for (double l : lambda)
    if (!(l >= 0.0) || !std::isfinite(l))
      throw Error("keypoint graph term: expected finite non-negative landmark weights");
  // In place once built: the functors hold the addresses of the values.
  if (options_.landmark_weights.empty()) {
    options_.landmark_weights = lambda;
  } else {
    std::copy(lambda.begin(), lambda.end(), options_.landmark_weights.begin());
  }
}

}  // namespace deepcap
