#include "losses/pose_prior_term.h"

#include <ceres/cost_function.h>

#include <cmath>
#include <string>

#include "core/error.h"

namespace deepcap {
namespace {

class PosePriorCost final : public ceres::CostFunction {
 public:
  PosePriorCost(const Eigen::VectorXd* target, double weight)
      : target_(target), sqrt_weight_(std::sqrt(weight)) {
    set_num_residuals(static_cast<int>(target->size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(target->size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = num_residuals();
    for (int d = 0; d < n; ++d) residuals[d] = sqrt_weight_ * (parameters[0][d] - (*target_)[d]);
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::MatrixXd>(jacobians[0], n, n) =
          sqrt_weight_ * Eigen::MatrixXd::Identity(n, n);
    }
    return true;
  }

 private:
  const Eigen::VectorXd* target_;
  const double sqrt_weight_;
};

}  // namespace

void PosePriorTerm::AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) {
  if (target_.size() == 0) target_ = context.character.rest_dofs;
  if (target_.size() != context.character.skeleton.NumDofs())
    throw Error("pose prior: expected a target of " +
                std::to_string(context.character.skeleton.NumDofs()) + " DOFs");
  sink->Add(std::make_unique<PosePriorCost>(&target_, weight_), nullptr,
            {context.state.parameters().dofs_block()});
}

void PosePriorTerm::SetTarget(const Eigen::VectorXd& target) {
  if (target_.size() != 0 && target.size() != target_.size())
    throw Error("pose prior: expected a target of " + std::to_string(target_.size()) + " DOFs");
  target_ = target;
}

}  // namespace deepcap
