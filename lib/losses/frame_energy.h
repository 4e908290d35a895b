// One frame's energy: the residual blocks of the five losses built once for a frame (rig,
// observations, character, graph, weights), for both consumers:
//  (a) MVBL: solve `problem()` (its EvaluationCallback is the FrameState, so the deformed mesh
//      and the boundary sets are shared by all functors and recomputed at each new point);
//  (b) training: Evaluate() at given parameter values, returning the cost and the gradient with
//      respect to chosen parameter groups only (the network's last-layer gradient J^T r).
// Each FrameEnergy owns its state and problem, so frames of a batch evaluate in parallel.
#pragma once

#include <ceres/problem.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "losses/frame_state.h"
#include "losses/keypoint_cost.h"
#include "losses/observations.h"

namespace deepcap {

enum LossTerm : unsigned {
  kKeypointTerm = 1u << 0,       // L_kp (Eq. 6), parameters dofs and t
  kLimitTerm = 1u << 1,          // L_limit (Eq. 7-8), parameters dofs
  kSilhouetteTerm = 1u << 2,     // L_sil (Eq. 11), parameters A, T
  kKeypointGraphTerm = 1u << 3,  // L_kpg (Eq. 12), parameters A, T
  kArapTerm = 1u << 4,           // L_arap (Eq. 13), parameters A, T
  kPoseTerms = kKeypointTerm | kLimitTerm,
  kDeformationTerms = kSilhouetteTerm | kKeypointGraphTerm | kArapTerm,
};

enum ParameterGroup : unsigned {
  kDofsGroup = 1u << 0,
  kTranslationGroup = 1u << 1,
  kNodeEulerGroup = 1u << 2,        // A, 3K values
  kNodeTranslationGroup = 1u << 3,  // T, 3K values
};

struct LossWeights {
  double keypoint = 1.0;
  double limit = 1000.0;
  double silhouette = 1.0;
  double keypoint_graph = 1.0;
  double arap = 1.0;
  double arap_soft_l1_scale_mm = 1.0;
  std::vector<double> landmark_weights;  // lambda_m; empty = all 1
  bool depth_aware_boundary = false;
  // The original's data-to-model silhouette pull (needs FrameObservations::contours).
  bool data_to_model = false;
  double data_to_model_weight = 1.0;
  // Residual rows per silhouette block: 0 = one per camera (times 4 with data-to-model), else the
  // compact layout of SilhouetteCost (same cost and gradient, far fewer zero rows to factor).
  int silhouette_rows = 0;
  // Joint refinement: the silhouette and keypoint-graph blocks also take the DOFs and t, with
  // the pose derivatives of the node skinning (FrameState::pose_derivatives).
  bool couple_pose = false;
};

class FrameEnergy {
 public:
  // References must outlive the energy. `graph` may be null when no deformation term is used.
  FrameEnergy(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
              const FrameObservations& observations, const LossWeights& weights, unsigned terms);

  FrameState& state() { return *state_; }
  ceres::Problem& problem() { return *problem_; }
  unsigned terms() const { return terms_; }

  double* dofs_block() { return state_->dofs.data(); }
  double* translation_block() { return state_->translation.data(); }
  double* euler_block(int node) { return &state_->node_euler[3 * node]; }
  double* node_translation_block(int node) { return &state_->node_translation[3 * node]; }
  // The blocks of the given groups in the gradient's order: dofs, t, A_0..A_{K-1}, T_0..T_{K-1}.
  std::vector<double*> Blocks(unsigned groups);

  // Holds the blocks of the groups constant (or variable again) in problem().
  void SetGroupsConstant(unsigned groups, bool constant);

  // Total cost at the current parameters (Ceres' 1/2 sum of robustified squared residuals) and,
  // if `gradient` is not null, its gradient w.r.t. `groups` (in Blocks(groups) order).
  double Evaluate(unsigned groups, Eigen::VectorXd* gradient);
  // Cost of each term at the current parameters, keyed by term name ("keypoint", "limit",
  // "silhouette", "keypoint_graph", "arap").
  std::map<std::string, double> CostPerTerm();

  // The observations passed at construction were changed in place (the next frame of a reused
  // energy: same cameras, same landmarks); the functors that copy detections re-read them.
  void ObservationsChanged();

  // lambda_m of the keypoint and keypoint-graph terms; takes effect at the next evaluation.
  void SetLandmarkWeights(const std::vector<double>& lambda);

 private:
  void AddBlock(LossTerm term, ceres::CostFunction* cost, ceres::LossFunction* loss,
                const std::vector<double*>& blocks);
  void AddKeypointGraphBlock(int landmark, double lambda);

  const Character& character_;
  const EmbeddedGraph* graph_;
  const Rig& rig_;
  const FrameObservations& observations_;
  LossWeights weights_;
  unsigned terms_;
  std::unique_ptr<FrameState> state_;
  std::unique_ptr<ceres::Problem> problem_;
  KeypointCost* keypoint_cost_ = nullptr;  // owned by the problem
  std::vector<double*> kpg_blocks_;        // A_g, T_g per landmark
  std::map<LossTerm, std::vector<ceres::ResidualBlockId>> blocks_by_term_;
};

}  // namespace deepcap
