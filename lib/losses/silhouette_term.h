// L_sil (Eq. 11) as an energy term: one SilhouetteCost per template vertex, over its nodes' A_k,
// T_k (and, coupled to the pose for the joint refinement, the DOFs and t). The functors read the
// energy's distance fields and the FrameState's boundary sets.
#pragma once

#include <vector>

#include "losses/energy_term.h"

namespace deepcap {

struct SilhouetteTermOptions {
  double weight = 1.0;
  double data_to_model_weight = 1.0;  // with data_to_model
  bool data_to_model = false;         // the original's data-to-model pull (needs contours)
  int rows = 0;                       // SilhouetteCost's compact layout (0: one row per camera)
  bool couple_pose = false;
  std::vector<int> vertices;  // the template vertices with a block (empty: every vertex)
};

class SilhouetteTerm final : public EnergyTerm {
 public:
  explicit SilhouetteTerm(const SilhouetteTermOptions& options) : options_(options) {}

  const char* name() const override { return "silhouette"; }
  unsigned parameter_groups() const override;
  ModelNeeds needs() const override;
  void AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) override;
  void ObservationsChanged(const FrameObservations& observations) override;

 private:
  void Check(const FrameObservations& observations, int cameras) const;

  SilhouetteTermOptions options_;
  int cameras_ = 0;
};

}  // namespace deepcap
