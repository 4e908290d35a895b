// L_arap (Eq. 13) as an energy term: one ARAP functor per directed graph edge, with the smooth
// L1 loss of MakeArapLoss, over A_k, T_k, T_l.
#pragma once

#include "losses/energy_term.h"

namespace deepcap {

struct ArapTermOptions {
  double weight = 1.0;
  double soft_l1_scale_mm = 1.0;
};

class ArapTerm final : public EnergyTerm {
 public:
  explicit ArapTerm(const ArapTermOptions& options) : options_(options) {}

  const char* name() const override { return "arap"; }
  unsigned parameter_groups() const override { return kDeformationGroups; }
  void AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) override;

 private:
  ArapTermOptions options_;
};

}  // namespace deepcap
