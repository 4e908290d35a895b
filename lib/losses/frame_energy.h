// One frame's (or training sample's) energy: a list of loss terms (EnergyTerm) whose residual
// blocks are built once per (character, graph, rig, terms), for both consumers:
//  (a) MVBL: solve problem() (built on first use; its EvaluationCallback is the FrameState, so
//      the deformed mesh and the boundary sets are shared by all functors and recomputed at
//      each new point);
//  (b) training: Evaluate() at the current parameters, returning the cost and the gradient with
//      respect to chosen parameter groups (the network's last-layer gradient J^T r), without a
//      Ceres program and without heap allocation once warm.
// SetObservations re-targets the energy to another frame's or sample's observations in place.
// One energy is used by one thread at a time; EnergyPool evaluates batches in parallel.
#pragma once

#include <ceres/problem.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "losses/energy_term.h"
#include "losses/frame_state.h"
#include "losses/loss_terms.h"
#include "losses/observations.h"

namespace deepcap {

class FrameEnergy {
 public:
  // References must outlive the energy; `observations` is copied. `graph` may be null when no
  // term needs one.
  FrameEnergy(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
              const FrameObservations& observations, std::vector<std::unique_ptr<EnergyTerm>> terms,
              const FrameStateOptions& state_options = {});
  // The built-in terms selected by `terms` (LossTerm bits), see loss_terms.h.
  FrameEnergy(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
              const FrameObservations& observations, const LossWeights& weights, unsigned terms,
              const LossLayout& layout = {});
  ~FrameEnergy();

  FrameState& state() { return *state_; }
  FrameParameters& parameters() { return state_->parameters(); }
  const FrameObservations& observations() const { return observations_; }
  int NumTerms() const { return static_cast<int>(terms_.size()); }
  EnergyTerm& term(int i) { return *terms_[i]; }
  int NumResidualBlocks() const { return static_cast<int>(blocks_.size()); }
  // The Ceres problem over all blocks, built on the first call.
  ceres::Problem& problem();

  double* dofs_block() { return parameters().dofs_block(); }
  double* translation_block() { return parameters().translation_block(); }
  double* euler_block(int node) { return parameters().euler_block(node); }
  double* node_translation_block(int node) { return parameters().node_translation_block(node); }
  // Holds the parameter blocks of the given groups constant (or variable again) in problem().
  void SetGroupsConstant(unsigned groups, bool constant);

  // Re-targets the energy to other observations (same cameras and landmarks) in place: the
  // detections, distance fields, contours, world_from_model (input camera) and labels.
  void SetObservations(const FrameObservations& observations);
  // lambda_m of the terms with landmarks (keypoint, keypoint graph); next evaluation on.
  void SetLandmarkWeights(const std::vector<double>& lambda);

  // Total cost at the current parameters (1/2 sum of robustified squared residuals, as Ceres)
  // and, when `gradient` is not null, its gradient w.r.t. `groups` (FrameParameters' layout:
  // dofs, t, A, T; a value no block touches gets 0). False when a block fails to evaluate or the
  // cost is not finite; *error then names the frame, the term and the cause.
  [[nodiscard]] bool TryEvaluate(unsigned groups, double* cost, Eigen::VectorXd* gradient,
                                 std::string* error);
  // One residual block's contribution at the current parameters, for solvers that assemble
  // their own normal equations: its residuals and its Jacobians w.r.t. the parameter blocks in
  // the visited groups (row-major, rows x size; null for blocks outside them), with the robust
  // loss's rho(s), rho'(s), rho''(s) at s = |r|^2 (1, 0 without a loss).
  struct BlockJacobian {
    int block = 0;
    int rows = 0;
    const double* residuals = nullptr;
    double* const* jacobians = nullptr;
    double rho[3] = {0, 1, 0};
    double squared = 0;
  };
  class BlockVisitor {
   public:
    virtual ~BlockVisitor() = default;
    virtual void Visit(const BlockJacobian& block) = 0;
  };
  // As TryEvaluate, handing each block with a Jacobian w.r.t. `groups` to `visitor` instead of
  // summing a gradient. `new_point` false reuses the model evaluated at the last call (the
  // parameters unchanged since).
  [[nodiscard]] bool TryEvaluateBlocks(unsigned groups, bool new_point, double* cost,
                                       BlockVisitor* visitor, std::string* error);
  // Block b's parameter blocks: sizes, groups and start within their group (see TryEvaluate).
  const std::vector<int32_t>& BlockSizes(int b) const {
    return blocks_[b].cost->parameter_block_sizes();
  }
  int BlockRows(int b) const { return blocks_[b].cost->num_residuals(); }
  const std::vector<ParameterGroup>& BlockGroups(int b) const { return blocks_[b].groups; }
  const std::vector<int>& BlockIndices(int b) const { return blocks_[b].indices; }

  // As TryEvaluate; throws Error on failure.
  double Evaluate(unsigned groups, Eigen::VectorXd* gradient);
  // Cost of each term at the current parameters, by term name; sums to Evaluate's cost.
  std::map<std::string, double> CostPerTerm();
  // Cost of term i at the last evaluation (no allocation).
  double LastTermCost(int i) const { return term_costs_[i]; }

 private:
  class Sink;
  struct Block {
    std::unique_ptr<ceres::CostFunction> cost;
    std::unique_ptr<ceres::LossFunction> loss;
    std::vector<double*> parameters;
    std::vector<ParameterGroup> groups;  // per parameter block
    std::vector<int> indices;            // per parameter block, its start within its group
    int term = 0;
  };
  class GradientSink;
  std::string FailureMessage(int term, const char* cause) const;

  const Character& character_;
  const EmbeddedGraph* graph_;
  const Rig& rig_;
  FrameObservations observations_;
  std::unique_ptr<FrameState> state_;
  std::vector<std::unique_ptr<EnergyTerm>> terms_;
  std::vector<Block> blocks_;
  std::unique_ptr<ceres::Problem> problem_;
  // Evaluation scratch, sized for the largest block.
  std::vector<double> residuals_, jacobians_;
  std::vector<double*> jacobian_blocks_;
  std::vector<double> term_costs_;
};

}  // namespace deepcap
