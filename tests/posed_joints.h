// The joint positions of a pose (forward kinematics), for tests that compare poses.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/kinematics.h"
#include "model/skeleton.h"

namespace deepcap::testing {

inline std::vector<Eigen::Vector3d> PosedJoints(const Skeleton& skeleton,
                                                const Eigen::VectorXd& dofs) {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(skeleton, dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d> joints;
  JointPositions(world_from_joint, &joints);
  return joints;
}

}  // namespace deepcap::testing
