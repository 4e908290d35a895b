#include "losses/frame_energy.h"

#include "core/error.h"
#include "losses/arap_cost.h"
#include "losses/keypoint_graph_cost.h"
#include "losses/limit_cost.h"
#include "losses/silhouette_cost.h"

namespace deepcap {

FrameEnergy::FrameEnergy(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
                         const FrameObservations& observations, const LossWeights& weights,
                         unsigned terms)
    : character_(character),
      graph_(graph),
      rig_(rig),
      observations_(observations),
      weights_(weights),
      terms_(terms) {
  if ((terms & kDeformationTerms) && !graph)
    throw Error("frame energy: deformation terms need a graph");
  state_ = std::make_unique<FrameState>(character, graph, rig);
  state_->depth_aware_boundary = weights.depth_aware_boundary;
  state_->pose_derivatives = weights.couple_pose;
  if (weights.data_to_model) {
    if (static_cast<int>(observations.contours.size()) != rig.Size())
      throw Error(
          "frame energy: the data-to-model term needs the masks' contours for every camera");
    state_->contours = &observations.contours;
  }
  ceres::Problem::Options options;
  options.evaluation_callback = state_.get();
  options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(options);
  std::vector<double> lambda = weights.landmark_weights;
  if (lambda.empty()) lambda.assign(character.landmarks.Size(), 1.0);

  if (terms & kKeypointTerm) {
    KeypointCostOptions kp;
    kp.weight = weights.keypoint;
    keypoint_cost_ =
        new KeypointCost(character.skeleton, character.landmarks, rig, observations, kp);
    keypoint_cost_->SetLandmarkWeights(lambda);
    AddBlock(kKeypointTerm, keypoint_cost_, nullptr, {dofs_block(), translation_block()});
  }
  if (terms & kLimitTerm) {
    AddBlock(kLimitTerm, new LimitCost(character.skeleton, weights.limit), nullptr, {dofs_block()});
  }
  if (terms & kSilhouetteTerm) {
    for (int i = 0; i < character.mesh.NumVertices(); ++i) {
      std::vector<double*> blocks;
      for (int e = graph->vertex_begin[i]; e < graph->vertex_begin[i + 1]; ++e) {
        blocks.push_back(euler_block(graph->vertex_node[e]));
        blocks.push_back(node_translation_block(graph->vertex_node[e]));
      }
      if (weights.couple_pose) blocks.insert(blocks.end(), {dofs_block(), translation_block()});
      AddBlock(kSilhouetteTerm,
               new SilhouetteCost(*state_, observations, i, weights.silhouette,
                                  weights.data_to_model_weight, weights.silhouette_rows,
                                  weights.couple_pose),
               nullptr, blocks);
    }
  }
  if (terms & kKeypointGraphTerm) {
    for (int m = 0; m < character.landmarks.Size(); ++m) AddKeypointGraphBlock(m, lambda[m]);
  }
  if (terms & kArapTerm) {
    for (int e = 0; e < graph->NumEdges(); ++e) {
      const int k = graph->edges[e][0], l = graph->edges[e][1];
      for (const auto& [from, to] : {std::pair{k, l}, std::pair{l, k}}) {
        AddBlock(kArapTerm, MakeArapCost(*graph, from, to).release(),
                 MakeArapLoss(weights.arap, graph->edge_weight[e], weights.arap_soft_l1_scale_mm)
                     .release(),
                 {euler_block(from), node_translation_block(from), node_translation_block(to)});
      }
    }
  }
}

void FrameEnergy::AddBlock(LossTerm term, ceres::CostFunction* cost, ceres::LossFunction* loss,
                           const std::vector<double*>& blocks) {
  blocks_by_term_[term].push_back(problem_->AddResidualBlock(cost, loss, blocks));
}

void FrameEnergy::AddKeypointGraphBlock(int landmark, double lambda) {
  const int g = graph_->landmark_node[landmark];
  std::vector<double*> blocks = {euler_block(g), node_translation_block(g)};
  if (weights_.couple_pose) blocks.insert(blocks.end(), {dofs_block(), translation_block()});
  AddBlock(kKeypointGraphTerm,
           MakeKeypointGraphCost(*state_, observations_, landmark, weights_.keypoint_graph, lambda,
                                 weights_.couple_pose)
               .release(),
           nullptr, blocks);
}

std::vector<double*> FrameEnergy::Blocks(unsigned groups) {
  std::vector<double*> blocks;
  auto add = [&](double* block) {
    if (problem_->HasParameterBlock(block)) blocks.push_back(block);
  };
  if (groups & kDofsGroup) add(dofs_block());
  if (groups & kTranslationGroup) add(translation_block());
  if (groups & kNodeEulerGroup)
    for (int k = 0; k < state_->NumNodes(); ++k) add(euler_block(k));
  if (groups & kNodeTranslationGroup)
    for (int k = 0; k < state_->NumNodes(); ++k) add(node_translation_block(k));
  return blocks;
}

void FrameEnergy::SetGroupsConstant(unsigned groups, bool constant) {
  for (double* block : Blocks(groups)) {
    if (constant) {
      problem_->SetParameterBlockConstant(block);
    } else {
      problem_->SetParameterBlockVariable(block);
    }
  }
}

double FrameEnergy::Evaluate(unsigned groups, Eigen::VectorXd* gradient) {
  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = Blocks(groups);
  options.apply_loss_function = true;
  options.num_threads = 1;
  double cost = 0;
  std::vector<double> g;
  problem_->Evaluate(options, &cost, nullptr, gradient ? &g : nullptr, nullptr);
  if (gradient) *gradient = Eigen::Map<Eigen::VectorXd>(g.data(), static_cast<int>(g.size()));
  return cost;
}

std::map<std::string, double> FrameEnergy::CostPerTerm() {
  static const std::map<LossTerm, const char*> names = {{kKeypointTerm, "keypoint"},
                                                        {kLimitTerm, "limit"},
                                                        {kSilhouetteTerm, "silhouette"},
                                                        {kKeypointGraphTerm, "keypoint_graph"},
                                                        {kArapTerm, "arap"}};
  // One model evaluation for all terms, then each functor directly (Problem::Evaluate per term
  // builds a program and re-runs the evaluation callback each time).
  state_->Update();
  std::map<std::string, double> costs;
  std::vector<double> residuals;
  std::vector<double*> blocks;
  for (const auto& [term, ids] : blocks_by_term_) {
    double total = 0;
    for (ceres::ResidualBlockId id : ids) {
      const ceres::CostFunction* cost = problem_->GetCostFunctionForResidualBlock(id);
      residuals.resize(cost->num_residuals());
      problem_->GetParameterBlocksForResidualBlock(id, &blocks);
      cost->Evaluate(blocks.data(), residuals.data(), nullptr);
      double squared = 0;
      for (double r : residuals) squared += r * r;
      if (const ceres::LossFunction* loss = problem_->GetLossFunctionForResidualBlock(id)) {
        double rho[3];
        loss->Evaluate(squared, rho);
        squared = rho[0];
      }
      total += 0.5 * squared;
    }
    costs[names.at(term)] = total;
  }
  return costs;
}

void FrameEnergy::ObservationsChanged() {
  if (keypoint_cost_) keypoint_cost_->SetDetections(observations_.keypoints);
}

void FrameEnergy::SetLandmarkWeights(const std::vector<double>& lambda) {
  if (static_cast<int>(lambda.size()) != character_.landmarks.Size())
    throw Error("frame energy: expected one landmark weight per landmark");
  weights_.landmark_weights = lambda;
  if (keypoint_cost_) keypoint_cost_->SetLandmarkWeights(lambda);
  // The keypoint-graph functors bake lambda in; rebuild them.
  if (terms_ & kKeypointGraphTerm) {
    for (ceres::ResidualBlockId id : blocks_by_term_[kKeypointGraphTerm])
      problem_->RemoveResidualBlock(id);
    blocks_by_term_[kKeypointGraphTerm].clear();
    for (int m = 0; m < character_.landmarks.Size(); ++m) AddKeypointGraphBlock(m, lambda[m]);
  }
}

}  // namespace deepcap
