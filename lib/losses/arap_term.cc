#include "losses/arap_term.h"

#include "core/error.h"
#include "losses/arap_cost.h"

namespace deepcap {

void ArapTerm::AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) {
  const EmbeddedGraph* graph = context.graph;
  if (!graph) throw Error("ARAP term: needs an embedded graph");
  FrameParameters& parameters = context.state.parameters();
  for (int e = 0; e < graph->NumEdges(); ++e) {
    const int k = graph->edges[e][0], l = graph->edges[e][1];
    for (const auto& [from, to] : {std::pair{k, l}, std::pair{l, k}}) {
      sink->Add(MakeArapCost(*graph, from, to),
                MakeArapLoss(options_.weight, graph->edge_weight[e], options_.soft_l1_scale_mm),
                {parameters.euler_block(from), parameters.node_translation_block(from),
                 parameters.node_translation_block(to)});
    }
  }
}

}  // namespace deepcap
