// L_limit (Eq. 7-8) as an energy term: one LimitCost over the DOF block.
#pragma once

#include "losses/energy_term.h"

namespace deepcap {

class LimitTerm final : public EnergyTerm {
 public:
  explicit LimitTerm(double weight) : weight_(weight) {}

  const char* name() const override { return "limit"; }
  unsigned parameter_groups() const override { return kDofsGroup; }
  void AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) override;

 private:
  double weight_;
};

}  // namespace deepcap
