#include "losses/limit_cost.h"

#include <cmath>
#include <cstring>
#include <string>

#include "core/error.h"

namespace deepcap {

LimitCost::LimitCost(const Skeleton& skeleton, double weight)
    : num_dofs_(skeleton.NumDofs()), sqrt_weight_(std::sqrt(weight)) {
  if (!(weight >= 0.0) || !std::isfinite(weight)) {
    throw Error("LimitCost: expected a finite non-negative weight, found " +
                std::to_string(weight));
  }
  for (int d = 0; d < skeleton.NumDofs(); ++d) {
    const Dof& dof = skeleton.dofs[d];
    if (!dof.has_limits) continue;
    if (!(dof.lower <= dof.upper)) {
      throw Error("LimitCost: DOF '" + dof.name + "': expected lower <= upper limit, found " +
                  std::to_string(dof.lower) + " > " + std::to_string(dof.upper));
    }
    dofs_.push_back(d);
    lower_.push_back(dof.lower);
    upper_.push_back(dof.upper);
  }
  set_num_residuals(static_cast<int>(dofs_.size()));
  mutable_parameter_block_sizes()->push_back(num_dofs_);
}

bool LimitCost::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const double* x = parameters[0];
  double* jacobian = jacobians != nullptr ? jacobians[0] : nullptr;
  if (jacobian != nullptr) std::memset(jacobian, 0, sizeof(double) * dofs_.size() * num_dofs_);
  for (size_t i = 0; i < dofs_.size(); ++i) {
    const double value = x[dofs_[i]];
    double r = 0.0, dr = 0.0;
    if (value > upper_[i]) {
      r = value - upper_[i];
      dr = 1.0;
    } else if (value < lower_[i]) {
      r = lower_[i] - value;
      dr = -1.0;
    }
    residuals[i] = sqrt_weight_ * r;
    if (jacobian != nullptr) jacobian[i * num_dofs_ + dofs_[i]] = sqrt_weight_ * dr;
  }
  return true;
}

}  // namespace deepcap
