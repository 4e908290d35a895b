// A weak pull of the DOFs towards a target pose (MVBL: the frame's starting pose, the previous
// solution), settling what the landmarks do not observe (redundant spine joints, limb twist):
//   residual_d = sqrt(weight) (dofs_d - target_d) for every DOF, so cost = weight/2 ||dofs - x||^2.
// `weight` is in px^2 per DOF unit^2 when it sits beside L_kp. The target changes in place.
#pragma once

#include <Eigen/Core>

#include "losses/energy_term.h"

namespace deepcap {

class PosePriorTerm final : public EnergyTerm {
 public:
  explicit PosePriorTerm(double weight) : weight_(weight) {}

  const char* name() const override { return "pose_prior"; }
  unsigned parameter_groups() const override { return kDofsGroup; }
  void AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) override;

  // The pose the DOFs are pulled to (Skeleton::NumDofs() values); the rest pose until set.
  void SetTarget(const Eigen::VectorXd& target);
  const Eigen::VectorXd& target() const { return target_; }

 private:
  double weight_;
  Eigen::VectorXd target_;
};

}  // namespace deepcap
