// L_kpg (Eq. 12) as an energy term: one keypoint-graph functor per landmark, over its node's A_g,
// T_g (and, coupled to the pose, the DOFs and t). lambda_m is read at each evaluation.
#pragma once

#include <vector>

#include "losses/energy_term.h"

namespace deepcap {

struct KeypointGraphTermOptions {
  double weight = 1.0;
  std::vector<double> landmark_weights;  // lambda_m; empty = all 1
  bool couple_pose = false;
};

class KeypointGraphTerm final : public EnergyTerm {
 public:
  explicit KeypointGraphTerm(const KeypointGraphTermOptions& options) : options_(options) {}

  const char* name() const override { return "keypoint_graph"; }
  unsigned parameter_groups() const override;
  ModelNeeds needs() const override;
  void AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) override;
  void ObservationsChanged(const FrameObservations& observations) override;
  void SetLandmarkWeights(const std::vector<double>& lambda) override;

 private:
  KeypointGraphTermOptions options_;
  int cameras_ = 0;
};

}  // namespace deepcap
