#include "losses/keypoint_term.h"

namespace deepcap {

unsigned KeypointTerm::parameter_groups() const {
  return options_.translation == KeypointTranslation::kTranslationBlock
             ? kDofsGroup | kTranslationGroup
             : kDofsGroup;
}

void KeypointTerm::AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) {
  KeypointCostOptions options;
  options.weight = options_.weight;
  options.translation = options_.translation;
  options.world_from_model = context.observations.world_from_model;
  auto cost =
      std::make_unique<KeypointCost>(context.character.skeleton, context.character.landmarks,
                                     context.rig, context.observations, options);
  if (!options_.landmark_weights.empty()) cost->SetLandmarkWeights(options_.landmark_weights);
  cost_ = cost.get();
  FrameParameters& parameters = context.state.parameters();
  std::vector<double*> blocks = {parameters.dofs_block()};
  if (options_.translation == KeypointTranslation::kTranslationBlock)
    blocks.push_back(parameters.translation_block());
  sink->Add(std::move(cost), nullptr, blocks);
}

void KeypointTerm::ObservationsChanged(const FrameObservations& observations) {
  cost_->SetWorldFromModel(observations.world_from_model);
  cost_->SetDetections(observations.keypoints);
}

void KeypointTerm::SetLandmarkWeights(const std::vector<double>& lambda) {
  cost_->SetLandmarkWeights(lambda);
}

}  // namespace deepcap
