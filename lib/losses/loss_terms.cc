#include "losses/loss_terms.h"

#include "losses/arap_term.h"
#include "losses/keypoint_graph_term.h"
#include "losses/keypoint_term.h"
#include "losses/limit_term.h"
#include "losses/silhouette_term.h"

namespace deepcap {
namespace {

using TermFactory = std::unique_ptr<EnergyTerm> (*)(const LossWeights&, const LossLayout&);

std::unique_ptr<EnergyTerm> MakeKeypoint(const LossWeights& w, const LossLayout& l) {
  return std::make_unique<KeypointTerm>(
      KeypointTermOptions{w.keypoint, l.keypoint_translation, w.landmark_weights});
}

std::unique_ptr<EnergyTerm> MakeLimit(const LossWeights& w, const LossLayout&) {
  return std::make_unique<LimitTerm>(w.limit);
}

std::unique_ptr<EnergyTerm> MakeSilhouette(const LossWeights& w, const LossLayout& l) {
  return std::make_unique<SilhouetteTerm>(SilhouetteTermOptions{
      w.silhouette, w.data_to_model, l.data_to_model, l.silhouette_rows, l.couple_pose, {}});
}

std::unique_ptr<EnergyTerm> MakeKeypointGraph(const LossWeights& w, const LossLayout& l) {
  return std::make_unique<KeypointGraphTerm>(
      KeypointGraphTermOptions{w.keypoint_graph, w.landmark_weights, l.couple_pose});
}

std::unique_ptr<EnergyTerm> MakeArap(const LossWeights& w, const LossLayout& l) {
  return std::make_unique<ArapTerm>(ArapTermOptions{w.arap, l.arap_soft_l1_scale_mm});
}

// The registry: one line per built-in term.
constexpr std::pair<LossTerm, TermFactory> kRegistry[] = {
    {kKeypointTerm, MakeKeypoint},
    {kLimitTerm, MakeLimit},
    {kSilhouetteTerm, MakeSilhouette},
    {kKeypointGraphTerm, MakeKeypointGraph},
    {kArapTerm, MakeArap},
};

}  // namespace

std::vector<std::unique_ptr<EnergyTerm>> MakeTerms(unsigned terms, const LossWeights& weights,
                                                   const LossLayout& layout) {
  std::vector<std::unique_ptr<EnergyTerm>> made;
  for (const auto& [term, make] : kRegistry)
    if (terms & term) made.push_back(make(weights, layout));
  return made;
}

FrameStateOptions StateOptions(const LossLayout& layout) {
  FrameStateOptions options;
  options.boundary.depth_aware = layout.depth_aware_boundary;
  return options;
}

}  // namespace deepcap
