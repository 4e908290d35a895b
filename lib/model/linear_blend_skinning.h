// Linear blend skinning of rest-pose vertices (double): vertex i moves by
//   sum_b w_ib * world_from_joint_pose[j_b] * world_from_joint_rest[j_b]^-1,
// where j_b = skin.bone_joint[b]. Vertices without influences stay where they are.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rigid_transform.h"
#include "model/skin.h"

namespace deepcap {

void LinearBlendSkinning(const Skin& skin,
                         const std::vector<RigidTransformd>& world_from_joint_pose,
                         const std::vector<RigidTransformd>& world_from_joint_rest,
                         const std::vector<Eigen::Vector3d>& rest_vertices,
                         std::vector<Eigen::Vector3d>* posed);

}  // namespace deepcap
