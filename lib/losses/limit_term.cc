#include "losses/limit_term.h"

#include "losses/limit_cost.h"

namespace deepcap {

void LimitTerm::AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) {
  sink->Add(std::make_unique<LimitCost>(context.character.skeleton, weight_), nullptr,
            {context.state.parameters().dofs_block()});
}

}  // namespace deepcap
