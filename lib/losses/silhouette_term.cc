#include "losses/silhouette_term.h"

#include "core/error.h"
#include "losses/silhouette_cost.h"

namespace deepcap {

unsigned SilhouetteTerm::parameter_groups() const {
  return kDeformationGroups | (options_.couple_pose ? kPoseGroups : 0u);
}

ModelNeeds SilhouetteTerm::needs() const {
  ModelNeeds needs;
  needs.boundaries = true;
  needs.contour_pulls = options_.data_to_model;
  needs.pose_derivatives = options_.couple_pose;
  return needs;
}

void SilhouetteTerm::Check(const FrameObservations& observations, int cameras) const {
  if (static_cast<int>(observations.distance_fields.size()) != cameras)
    throw Error("silhouette term: expected one mask (distance field) per camera");
  if (options_.data_to_model && static_cast<int>(observations.contours.size()) != cameras)
    throw Error(
        "silhouette term: the data-to-model pull needs the masks' contours for every camera");
}

void SilhouetteTerm::AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) {
  const EmbeddedGraph* graph = context.graph;
  if (!graph) throw Error("silhouette term: needs an embedded graph");
  cameras_ = context.rig.Size();
  Check(context.observations, cameras_);
  FrameParameters& parameters = context.state.parameters();
  const int num_vertices = context.character.mesh.NumVertices();
  std::vector<int> vertices = options_.vertices;
  if (vertices.empty())
    for (int i = 0; i < num_vertices; ++i) vertices.push_back(i);
  for (int i : vertices) {
    if (i < 0 || i >= num_vertices) throw Error("silhouette term: a vertex out of range");
    std::vector<double*> blocks;
    for (int e = graph->vertex_begin[i]; e < graph->vertex_begin[i + 1]; ++e) {
      blocks.push_back(parameters.euler_block(graph->vertex_node[e]));
      blocks.push_back(parameters.node_translation_block(graph->vertex_node[e]));
    }
    if (options_.couple_pose)
      blocks.insert(blocks.end(), {parameters.dofs_block(), parameters.translation_block()});
    sink->Add(std::make_unique<SilhouetteCost>(context.state, context.observations, i,
                                               options_.weight, options_.data_to_model_weight,
                                               options_.rows, options_.couple_pose),
              nullptr, blocks);
  }
}

void SilhouetteTerm::ObservationsChanged(const FrameObservations& observations) {
  Check(observations, cameras_);
}

}  // namespace deepcap
