#include "losses/frame_energy.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace deepcap {

class FrameEnergy::Sink final : public ResidualBlockSink {
 public:
  Sink(FrameEnergy* energy, int term) : energy_(energy), term_(term) {}

  void Add(std::unique_ptr<ceres::CostFunction> cost, std::unique_ptr<ceres::LossFunction> loss,
           const std::vector<double*>& parameters) override {
    const std::vector<int32_t>& sizes = cost->parameter_block_sizes();
    if (sizes.size() != parameters.size())
      throw Error(std::string("frame energy: the ") + energy_->terms_[term_]->name() +
                  " term gave a block with the wrong number of parameter blocks");
    Block block;
    block.term = term_;
    block.parameters = parameters;
    const FrameParameters& storage = energy_->parameters();
    for (size_t p = 0; p < parameters.size(); ++p) {
      ParameterGroup group;
      int index;
      if (!storage.Locate(parameters[p], &group, &index))
        throw Error(std::string("frame energy: the ") + energy_->terms_[term_]->name() +
                    " term gave a parameter block outside the frame's parameters");
      block.groups.push_back(group);
      block.indices.push_back(index);
    }
    block.cost = std::move(cost);
    block.loss = std::move(loss);
    energy_->blocks_.push_back(std::move(block));
  }

 private:
  FrameEnergy* energy_;
  int term_;
};

FrameEnergy::FrameEnergy(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
                         const FrameObservations& observations, const LossWeights& weights,
                         unsigned terms, const LossLayout& layout)
    : FrameEnergy(character, graph, rig, observations, MakeTerms(terms, weights, layout),
                  StateOptions(layout)) {}

FrameEnergy::FrameEnergy(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
                         const FrameObservations& observations,
                         std::vector<std::unique_ptr<EnergyTerm>> terms,
                         const FrameStateOptions& state_options)
    : character_(character),
      graph_(graph),
      rig_(rig),
      observations_(observations),
      state_(std::make_unique<FrameState>(character, graph, rig, state_options)),
      terms_(std::move(terms)) {
  ModelNeeds needs;
  for (const auto& term : terms_) needs |= term->needs();
  state_->SetNeeds(needs);
  state_->SetContours(&observations_.contours);
  state_->SetWorldFromModel(observations_.world_from_model);
  const TermContext context{character, graph, rig, *state_, observations_};
  for (int t = 0; t < NumTerms(); ++t) {
    for (int u = 0; u < t; ++u)
      if (std::string(terms_[u]->name()) == terms_[t]->name())
        throw Error(std::string("frame energy: two terms are named ") + terms_[t]->name());
    Sink sink(this, t);
    terms_[t]->AddResidualBlocks(context, &sink);
  }
  size_t residuals = 0, jacobian = 0, parameter_blocks = 0;
  for (const Block& block : blocks_) {
    const size_t rows = block.cost->num_residuals();
    size_t columns = 0;
    for (int32_t size : block.cost->parameter_block_sizes()) columns += size;
    residuals = std::max(residuals, rows);
    jacobian = std::max(jacobian, rows * columns);
    parameter_blocks = std::max(parameter_blocks, block.parameters.size());
  }
  residuals_.resize(residuals);
  jacobians_.resize(jacobian);
  jacobian_blocks_.resize(parameter_blocks);
  term_costs_.assign(terms_.size(), 0.0);
}

FrameEnergy::~FrameEnergy() = default;

ceres::Problem& FrameEnergy::problem() {
  if (problem_) return *problem_;
  ceres::Problem::Options options;
  options.evaluation_callback = state_.get();
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(options);
  for (Block& block : blocks_)
    problem_->AddResidualBlock(block.cost.get(), block.loss.get(), block.parameters);
  return *problem_;
}

void FrameEnergy::SetGroupsConstant(unsigned groups, bool constant) {
  ceres::Problem& p = problem();
  std::vector<double*> blocks;
  if (groups & kDofsGroup) blocks.push_back(dofs_block());
  if (groups & kTranslationGroup) blocks.push_back(translation_block());
  for (int k = 0; k < state_->NumNodes(); ++k) {
    if (groups & kNodeEulerGroup) blocks.push_back(euler_block(k));
    if (groups & kNodeTranslationGroup) blocks.push_back(node_translation_block(k));
  }
  for (double* block : blocks) {
    if (!p.HasParameterBlock(block)) continue;
    if (constant) {
      p.SetParameterBlockConstant(block);
    } else {
      p.SetParameterBlockVariable(block);
    }
  }
}

void FrameEnergy::SetObservations(const FrameObservations& observations) {
  // Assignment reuses the storage of vectors of the same size (no allocation once warm); the
  // distance fields' images are shared, not copied.
  observations_.keypoints = observations.keypoints;
  observations_.distance_fields = observations.distance_fields;
  observations_.contours = observations.contours;
  observations_.world_from_model = observations.world_from_model;
  observations_.frame = observations.frame;
  observations_.input_camera = observations.input_camera;
  state_->SetWorldFromModel(observations_.world_from_model);
  for (const auto& term : terms_) term->ObservationsChanged(observations_);
}

void FrameEnergy::SetLandmarkWeights(const std::vector<double>& lambda) {
  if (static_cast<int>(lambda.size()) != character_.landmarks.Size())
    throw Error("frame energy: expected one landmark weight per landmark");
  for (const auto& term : terms_) term->SetLandmarkWeights(lambda);
}

std::string FrameEnergy::FailureMessage(int term, const char* cause) const {
  std::string where = "frame energy";
  if (observations_.frame >= 0) where = "frame " + std::to_string(observations_.frame);
  if (observations_.input_camera >= 0)
    where += ", input camera " + std::to_string(observations_.input_camera);
  return where + ": the " + terms_[term]->name() + " term cannot be evaluated: " + cause;
}

// Sums rho' J^T r into a gradient laid out over `groups` (TryEvaluate).
class FrameEnergy::GradientSink final : public BlockVisitor {
 public:
  GradientSink(const FrameEnergy& energy, const int* offsets, Eigen::VectorXd* gradient)
      : energy_(energy), offsets_(offsets), gradient_(gradient) {}

  void Visit(const BlockJacobian& b) override {
    if (b.squared == 0.0) return;
    // d/dx 1/2 rho(|r|^2) = rho' J^T r (J row-major, rows x size per parameter block).
    const Block& block = energy_.blocks_[b.block];
    const std::vector<int32_t>& sizes = block.cost->parameter_block_sizes();
    const Eigen::Map<const Eigen::VectorXd> r(b.residuals, b.rows);
    for (size_t p = 0; p < sizes.size(); ++p) {
      if (!b.jacobians[p]) continue;
      const int offset = offsets_[__builtin_ctz(block.groups[p])] + block.indices[p];
      const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
          j(b.jacobians[p], b.rows, sizes[p]);
      gradient_->segment(offset, sizes[p]).noalias() += b.rho[1] * (j.transpose() * r);
    }
  }

 private:
  const FrameEnergy& energy_;
  const int* offsets_;
  Eigen::VectorXd* gradient_;
};

bool FrameEnergy::TryEvaluate(unsigned groups, double* cost, Eigen::VectorXd* gradient,
                              std::string* error) {
  if (!gradient) return TryEvaluateBlocks(0, true, cost, nullptr, error);
  const FrameParameters& parameters = state_->parameters();
  int offsets[4] = {-1, -1, -1, -1};  // by group bit index
  const int size = parameters.GroupsSize(groups);
  if (gradient->size() != size) gradient->resize(size);
  gradient->setZero();
  for (int g = 0; g < 4; ++g)
    offsets[g] = parameters.GroupOffset(groups, static_cast<ParameterGroup>(1u << g));
  GradientSink sink(*this, offsets, gradient);
  return TryEvaluateBlocks(groups, true, cost, &sink, error);
}

bool FrameEnergy::TryEvaluateBlocks(unsigned groups, bool new_point, double* cost,
                                    BlockVisitor* visitor, std::string* error) {
  const bool jacobians = visitor != nullptr && groups != 0;
  state_->PrepareForEvaluation(jacobians, new_point);
  std::fill(term_costs_.begin(), term_costs_.end(), 0.0);
  BlockJacobian visited;
  visited.residuals = residuals_.data();
  visited.jacobians = jacobian_blocks_.data();
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const Block& block = blocks_[b];
    const std::vector<int32_t>& sizes = block.cost->parameter_block_sizes();
    const int rows = block.cost->num_residuals();
    const int num_blocks = static_cast<int>(sizes.size());
    bool any_jacobian = false;
    if (jacobians) {
      double* next = jacobians_.data();
      for (int p = 0; p < num_blocks; ++p) {
        const bool wanted = (groups & block.groups[p]) != 0;
        jacobian_blocks_[p] = wanted ? next : nullptr;
        if (wanted) {
          next += rows * sizes[p];
          any_jacobian = true;
        }
      }
    }
    double* residuals = residuals_.data();
    if (!block.cost->Evaluate(block.parameters.data(), residuals,
                              any_jacobian ? jacobian_blocks_.data() : nullptr)) {
      if (error) *error = FailureMessage(block.term, terms_[block.term]->FailureCause());
      return false;
    }
    double squared = 0;
    for (int r = 0; r < rows; ++r) squared += residuals[r] * residuals[r];
    if (!std::isfinite(squared)) {
      if (error) *error = FailureMessage(block.term, "a residual is not finite");
      return false;
    }
    double rho[3] = {squared, 1.0, 0.0};
    if (block.loss) block.loss->Evaluate(squared, rho);
    if (!std::isfinite(rho[0])) {
      if (error) *error = FailureMessage(block.term, "its robust loss is not finite");
      return false;
    }
    term_costs_[block.term] += 0.5 * rho[0];
    if (!any_jacobian) continue;
    visited.block = static_cast<int>(b);
    visited.rows = rows;
    visited.squared = squared;
    std::copy(rho, rho + 3, visited.rho);
    visitor->Visit(visited);
  }
  double total = 0;
  for (double c : term_costs_) total += c;
  *cost = total;
  return true;
}

double FrameEnergy::Evaluate(unsigned groups, Eigen::VectorXd* gradient) {
  double cost = 0;
  std::string error;
  if (!TryEvaluate(groups, &cost, gradient, &error)) throw Error(error);
  return cost;
}

std::map<std::string, double> FrameEnergy::CostPerTerm() {
  Evaluate(0, nullptr);
  std::map<std::string, double> costs;
  for (int t = 0; t < NumTerms(); ++t) costs[terms_[t]->name()] = term_costs_[t];
  return costs;
}

}  // namespace deepcap
