// L_kp (Eq. 6) as an energy term: one KeypointCost over all cameras and landmarks. In
// translation-block mode its blocks are [dofs, t] (MVBL); with the global alignment [dofs] alone
// (PoseNet training, world_from_model = R_c'^T from the observations).
#pragma once

#include <vector>

#include "losses/energy_term.h"
#include "losses/keypoint_cost.h"

namespace deepcap {

struct KeypointTermOptions {
  double weight = 1.0;
  KeypointTranslation translation = KeypointTranslation::kTranslationBlock;
  std::vector<double> landmark_weights;  // lambda_m; empty = all 1
};

class KeypointTerm final : public EnergyTerm {
 public:
  explicit KeypointTerm(const KeypointTermOptions& options) : options_(options) {}

  const char* name() const override { return "keypoint"; }
  unsigned parameter_groups() const override;
  void AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) override;
  void ObservationsChanged(const FrameObservations& observations) override;
  void SetLandmarkWeights(const std::vector<double>& lambda) override;
  const char* FailureCause() const override { return "a landmark is behind a camera"; }

 private:
  KeypointTermOptions options_;
  KeypointCost* cost_ = nullptr;  // owned by the energy
};

}  // namespace deepcap
