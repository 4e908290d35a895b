// The built-in loss terms of the paper and how to select them: weights (how much each term
// counts) and layout (how a term is built) are separate structs.
#pragma once

#include <memory>
#include <vector>

#include "losses/energy_term.h"
#include "losses/keypoint_cost.h"

namespace deepcap {

enum LossTerm : unsigned {
  kKeypointTerm = 1u << 0,       // L_kp (Eq. 6): dofs and t (or dofs alone, global alignment)
  kLimitTerm = 1u << 1,          // L_limit (Eq. 7-8): dofs
  kSilhouetteTerm = 1u << 2,     // L_sil (Eq. 11): A, T
  kKeypointGraphTerm = 1u << 3,  // L_kpg (Eq. 12): A, T
  kArapTerm = 1u << 4,           // L_arap (Eq. 13): A, T
  kPoseTerms = kKeypointTerm | kLimitTerm,
  kDeformationTerms = kSilhouetteTerm | kKeypointGraphTerm | kArapTerm,
};

struct LossWeights {
  double keypoint = 1.0;
  double limit = 1000.0;
  double silhouette = 1.0;
  double keypoint_graph = 1.0;
  double arap = 1.0;
  double data_to_model = 1.0;            // the data-to-model silhouette pull (LossLayout)
  std::vector<double> landmark_weights;  // lambda_m; empty = all 1
};

struct LossLayout {
  // kTranslationBlock: t is a parameter (MVBL); kGlobalAlignment: t is the closed form of the
  // global alignment layer and L_kp depends on the DOFs alone (PoseNet training).
  KeypointTranslation keypoint_translation = KeypointTranslation::kTranslationBlock;
  // Residual rows per silhouette block: 0 = one per camera (times 4 with data-to-model), else the
  // compact layout of SilhouetteCost (same cost and gradient, far fewer zero rows to factor and
  // to fill): a DDC vertex is a boundary vertex in at most 4 of 14 cameras 90% of the time.
  int silhouette_rows = 4;
  // Joint refinement: the silhouette and keypoint-graph blocks also take the DOFs and t, with
  // the pose derivatives of the node skinning.
  bool couple_pose = false;
  bool depth_aware_boundary = false;
  // The original's data-to-model silhouette pull (needs FrameObservations::contours).
  bool data_to_model = false;
  double arap_soft_l1_scale_mm = 1.0;  // the scale of ARAP's smooth L1 loss
};

// The terms selected by `terms` (LossTerm bits), in the order of the LossTerm bits.
std::vector<std::unique_ptr<EnergyTerm>> MakeTerms(unsigned terms, const LossWeights& weights,
                                                   const LossLayout& layout);
// The FrameState options the layout asks for.
FrameStateOptions StateOptions(const LossLayout& layout);

}  // namespace deepcap
