// The pose prior L_limit (Eq. 7-8) as a Ceres cost function over the DOF block: one residual per
// DOF with limits (Skeleton::dofs, DOF units), r = sqrt(weight) * (x - hi) above the upper limit,
// sqrt(weight) * (lo - x) below the lower one and 0 inside, so r^2 = weight * Psi(x). The
// residual is continuous with a kink at the limits; its derivative there is taken as 0.
#pragma once

#include <ceres/cost_function.h>

#include <vector>

#include "model/skeleton.h"

namespace deepcap {

class LimitCost final : public ceres::CostFunction {
 public:
  explicit LimitCost(const Skeleton& skeleton, double weight = 1.0);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // The DOF of each residual.
  const std::vector<int>& limited_dofs() const { return dofs_; }

 private:
  int num_dofs_;
  double sqrt_weight_;
  std::vector<int> dofs_;
  std::vector<double> lower_, upper_;
};

}  // namespace deepcap
