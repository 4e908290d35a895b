#include "io/export_skeleton.h"

#include "core/error.h"
#include "model/kinematics.h"

namespace deepcap {

ExportSkeleton::ExportSkeleton(const Skeleton& skeleton, const Skin& skin,
                               const Eigen::VectorXd& rest_dofs) {
  const int n = skeleton.NumJoints();
  if (rest_dofs.size() != skeleton.NumDofs())
    throw Error("export skeleton: expected " + std::to_string(skeleton.NumDofs()) +
                " rest DOFs, found " + std::to_string(rest_dofs.size()));
  std::vector<int> children(n, 0);
  for (const Joint& joint : skeleton.joints)
    if (joint.parent >= 0) ++children[joint.parent];
  std::vector<bool> bound(n, false);
  for (int joint : skin.bone_joint)
    if (joint >= 0 && joint < n) bound[joint] = true;
  // Joint j continues its parent's chain when it sits at the same place and is the parent's only
  // child, unless it is a rotation after a prismatic joint that follows a rotation (a second
  // pivot, displaced from the first) or would move a bound parent's frame (only a prismatic joint
  // after the chain's pivot leaves it in place).
  std::vector<bool> continues(n, false), rotates(n, false), displaced(n, false);
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    const bool revolute = joint.type == JointType::kRevolute;
    const int p = joint.parent;
    continues[j] = p >= 0 && children[p] == 1 &&
                   (joint.offset * joint.scale).squaredNorm() == 0.0 &&
                   !(revolute && displaced[p]) && (!bound[p] || (!revolute && rotates[p]));
    rotates[j] = revolute || (continues[j] && rotates[p]);
    displaced[j] = continues[j] && (displaced[p] || (!revolute && rotates[p]));
  }
  // A chain ends where the next joint does not continue it. Its export joint stands for its last
  // rotation (the pivot), or its last joint when nothing rotates; prismatic joints after the
  // pivot only move the children, whose offsets then include them.
  std::vector<bool> ends(n, true);
  for (int j = 0; j < n; ++j)
    if (continues[j]) ends[skeleton.joints[j].parent] = false;
  std::vector<int> chain_of(n, -1);  // the export joint of each joint's chain
  export_of_joint_.assign(n, -1);
  for (int j = 0; j < n; ++j) {
    if (!ends[j]) continue;
    std::vector<int> chain = {j};
    while (continues[chain.back()]) chain.push_back(skeleton.joints[chain.back()].parent);
    int pivot = j;
    for (int k : chain) {  // from the end: the last revolute joint
      if (skeleton.joints[k].type == JointType::kRevolute) {
        pivot = k;
        break;
      }
    }
    ExportJoint e;
    e.name = skeleton.joints[pivot].name;
    e.joint = pivot;
    // The chain's first joint hangs from the end of the parent chain, already numbered.
    const int parent = skeleton.joints[chain.back()].parent;
    e.parent = parent < 0 ? -1 : chain_of[parent];
    const int index = static_cast<int>(joints_.size());
    for (int k : chain) chain_of[k] = index;
    export_of_joint_[pivot] = index;
    joints_.push_back(e);
  }
  chain_of_joint_ = chain_of;
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(skeleton, rest_dofs.data(), &world_from_joint);
  for (const ExportJoint& e : joints_) {
    rest_rotation_.push_back(world_from_joint[e.joint].rotation);
    rest_.emplace_back(Eigen::Matrix3d::Identity(), world_from_joint[e.joint].translation);
  }
}

std::vector<int> ExportSkeleton::Roots() const {
  std::vector<int> roots;
  for (int j = 0; j < NumJoints(); ++j)
    if (joints_[j].parent < 0) roots.push_back(j);
  return roots;
}

std::vector<RigidTransformd> ExportSkeleton::Pose(
    const std::vector<RigidTransformd>& world_from_joint) const {
  std::vector<RigidTransformd> pose(joints_.size());
  for (size_t j = 0; j < joints_.size(); ++j) {
    const RigidTransformd& w = world_from_joint.at(joints_[j].joint);
    pose[j] = RigidTransformd(w.rotation * rest_rotation_[j].transpose(), w.translation);
  }
  return pose;
}

RigidTransformd ExportSkeleton::Local(const std::vector<RigidTransformd>& pose, int j) const {
  const int parent = joints_[j].parent;
  return parent < 0 ? pose[j] : pose[parent].Inverse() * pose[j];
}

}  // namespace deepcap
