#include "layers/posed_surface.h"

#include <string>

#include "core/error.h"
#include "model/kinematics.h"

namespace deepcap {
namespace {

void CheckLength(const std::vector<double>& values, int expected, const char* what) {
  if (!values.empty() && static_cast<int>(values.size()) != expected)
    throw Error(std::string("posed surface: expected ") + std::to_string(expected) + " values of " +
                what + ", found " + std::to_string(values.size()));
}

}  // namespace

std::vector<Eigen::Vector3d> PosedSurface(const Character& character, const DeformationLayer* layer,
                                          const Eigen::VectorXd& dofs,
                                          const Eigen::Vector3d& translation,
                                          const std::vector<double>& node_euler,
                                          const std::vector<double>& node_translation,
                                          SkinningMethod skinning) {
  const Skeleton& skeleton = character.skeleton;
  if (dofs.size() != skeleton.NumDofs())
    throw Error("posed surface: expected " + std::to_string(skeleton.NumDofs()) + " DOFs, found " +
                std::to_string(dofs.size()));
  const int node_values = layer ? 3 * layer->NumNodes() : 0;
  CheckLength(node_euler, node_values, "A (node rotations)");
  CheckLength(node_translation, node_values, "T (node translations)");
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(skeleton, dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d> vertices;
  if (layer) {
    DeformationOutput<double> deformed;
    layer->Evaluate(world_from_joint, node_euler.empty() ? nullptr : node_euler.data(),
                    node_translation.empty() ? nullptr : node_translation.data(), nullptr, false,
                    &deformed);
    vertices = std::move(deformed.vertices);
  } else {
    std::vector<RigidTransformd> rest_joint_from_world, bones;
    ComputeWorldFromJoint(skeleton, character.rest_dofs.data(), &rest_joint_from_world);
    for (RigidTransformd& t : rest_joint_from_world) t = t.Inverse();
    ComputeBoneTransforms(character.skin, world_from_joint, rest_joint_from_world, &bones);
    SkinPoints(character.skin, bones, character.mesh.vertices, skinning, &vertices);
  }
  // Skipped for t = 0, so a pose without t is bit for bit the layer's or the skinning's output.
  if (!translation.isZero())
    for (Eigen::Vector3d& v : vertices) v += translation;
  return vertices;
}

}  // namespace deepcap
