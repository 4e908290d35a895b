#include "layers/deformation_layer.h"

#include "core/error.h"
#include "model/kinematics.h"

namespace deepcap {

DeformationLayer::DeformationLayer(const Character& character, const EmbeddedGraph& graph)
    : character_(character), graph_(graph) {
  if (static_cast<int>(graph.vertex_begin.size()) != character.mesh.NumVertices() + 1)
    throw Error("deformation layer: the graph was built for " +
                std::to_string(static_cast<int>(graph.vertex_begin.size()) - 1) +
                " vertices, the character has " + std::to_string(character.mesh.NumVertices()));
  std::vector<RigidTransformd> rest;
  ComputeWorldFromJoint(character.skeleton, character.rest_dofs.data(), &rest);
  rest_joint_from_world_.resize(rest.size());
  for (size_t j = 0; j < rest.size(); ++j) rest_joint_from_world_[j] = rest[j].Inverse();
  LandmarkPositions(character.skeleton, character.landmarks, rest, &rest_landmarks_);
  if (static_cast<int>(graph.landmark_node.size()) != character.landmarks.Size())
    throw Error("deformation layer: the graph attaches " +
                std::to_string(graph.landmark_node.size()) + " landmarks, the character has " +
                std::to_string(character.landmarks.Size()));
}

}  // namespace deepcap
