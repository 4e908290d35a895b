#include "model/linear_blend_skinning.h"

#include "core/error.h"

namespace deepcap {

void LinearBlendSkinning(const Skin& skin,
                         const std::vector<RigidTransformd>& world_from_joint_pose,
                         const std::vector<RigidTransformd>& world_from_joint_rest,
                         const std::vector<Eigen::Vector3d>& rest_vertices,
                         std::vector<Eigen::Vector3d>* posed) {
  if (skin.NumVertices() != static_cast<int>(rest_vertices.size()))
    throw Error("LinearBlendSkinning: skin has " + std::to_string(skin.NumVertices()) +
                " vertices, rest mesh " + std::to_string(rest_vertices.size()));
  if (world_from_joint_pose.size() != world_from_joint_rest.size())
    throw Error("LinearBlendSkinning: pose and rest joint counts differ");
  // One posed_from_rest transform per bone, then a weighted sum of 3x4 matrices per vertex.
  std::vector<RigidTransformd> pose_from_rest(skin.NumBones());
  for (int b = 0; b < skin.NumBones(); ++b) {
    const int j = skin.bone_joint[b];
    if (j < 0 || j >= static_cast<int>(world_from_joint_pose.size()))
      throw Error("LinearBlendSkinning: bone '" + skin.bone_names[b] + "' has no joint");
    pose_from_rest[b] = world_from_joint_pose[j] * world_from_joint_rest[j].Inverse();
  }
  posed->resize(rest_vertices.size());
  for (int i = 0; i < skin.NumVertices(); ++i) {
    const int begin = skin.vertex_begin[i], end = skin.vertex_begin[i + 1];
    if (begin == end) {
      (*posed)[i] = rest_vertices[i];
      continue;
    }
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Zero();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    for (int k = begin; k < end; ++k) {
      const RigidTransformd& t = pose_from_rest[skin.influence_bone[k]];
      rotation += skin.influence_weight[k] * t.rotation;
      translation += skin.influence_weight[k] * t.translation;
    }
    (*posed)[i] = rotation * rest_vertices[i] + translation;
  }
}

}  // namespace deepcap
