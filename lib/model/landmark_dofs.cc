#include "model/landmark_dofs.h"

#include <algorithm>
#include <random>

#include "model/kinematics.h"

namespace deepcap {

std::vector<bool> DofsMovingLandmarks(const Skeleton& skeleton, const LandmarkSet& landmarks) {
  constexpr int kPoses = 4;
  constexpr double kStep = 1e-3;         // DOF units
  constexpr double kMinMotionMm = 1e-6;  // far above round-off, far below any real lever arm
  const int num_dofs = skeleton.NumDofs();
  std::vector<bool> prismatic(num_dofs, false);
  for (int d = 0; d < num_dofs; ++d)
    for (const DofJoint& dj : skeleton.dofs[d].joints)
      prismatic[d] = prismatic[d] ||
                     (skeleton.joints[dj.joint].type == JointType::kPrismatic && dj.weight != 0);
  std::vector<bool> moves(num_dofs, false);
  std::mt19937 random(1);
  std::vector<double> dofs(num_dofs);
  std::vector<RigidTransformd> world_from_joint;
  std::vector<Eigen::Vector3d> base, moved;
  for (int pose = 0; pose < kPoses; ++pose) {
    for (int d = 0; d < num_dofs; ++d) {
      const Dof& dof = skeleton.dofs[d];
      double lower = -1, upper = 1;
      if (dof.has_limits) {
        lower = std::clamp(dof.lower, -1.0, 1.0);
        upper = std::clamp(dof.upper, lower, 1.0);
      }
      dofs[d] = prismatic[d] ? 0.0 : std::uniform_real_distribution<double>(lower, upper)(random);
    }
    ComputeWorldFromJoint(skeleton, dofs.data(), &world_from_joint);
    LandmarkPositions(skeleton, landmarks, world_from_joint, &base);
    for (int d = 0; d < num_dofs; ++d) {
      if (moves[d]) continue;
      const double saved = dofs[d];
      dofs[d] += kStep;
      ComputeWorldFromJoint(skeleton, dofs.data(), &world_from_joint);
      LandmarkPositions(skeleton, landmarks, world_from_joint, &moved);
      dofs[d] = saved;
      for (size_t m = 0; m < base.size() && !moves[d]; ++m)
        moves[d] = (moved[m] - base[m]).norm() > kMinMotionMm;
    }
  }
  return moves;
}

}  // namespace deepcap
