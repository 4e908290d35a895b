// The skeleton as the exporters write it (io/bvh_writer.h, io/gltf_writer.h). A deepcap skeleton
// is a tree of one-axis joints (model/skeleton.h): a Skeletool body joint is a chain such as
// Spine3_ty -> Spine3_ry -> Spine3_rz -> Spine3_rx at one place. Each such chain becomes one
// export joint, named after the chain's last revolute joint (its pivot: the frame that carries
// the whole chain's rotation), so its world position in a frame is what `deepcap pose
// --joints_out` writes under that name.
//
// A chain continues from a joint to its only child when the child sits at the same place (zero
// offset), unless the child is a revolute joint after a prismatic joint that follows a revolute
// one (a second pivot) or after a joint the skin binds (each bound joint keeps its frame).
// Prismatic joints after the pivot (Skeletool's bone-length joints such as LeftArmScale) stay in
// the chain and only move the children, whose offsets include them. A bone bound to a joint
// follows the export joint of that joint's chain: the same motion while the bone-length DOFs keep
// their rest values.
//
// Export joints rest at the character's rest pose (the template's pose) with every rotation the
// identity: in a frame, an export joint's world transform has the rotation
// R_pivot(frame) * R_pivot(rest)^T and the pivot's world position (mm). Exporters write per joint
// the rotation relative to the parent's, so the rest pose is all zeros.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/rigid_transform.h"
#include "model/skeleton.h"
#include "model/skin.h"

namespace deepcap {

struct ExportJoint {
  std::string name;  // the skeleton joint it stands for (its chain's pivot)
  int joint = -1;    // that joint's index in Skeleton::joints
  int parent = -1;   // index of the parent export joint, -1 for a root
};

class ExportSkeleton final {
 public:
  // `rest_dofs`: the rest pose (Character::rest_dofs). `skin` may be empty (no bones).
  ExportSkeleton(const Skeleton& skeleton, const Skin& skin, const Eigen::VectorXd& rest_dofs);

  int NumJoints() const { return static_cast<int>(joints_.size()); }
  const std::vector<ExportJoint>& joints() const { return joints_; }
  // The export joint standing for skeleton joint `joint` (its pivot); -1 for any other joint.
  int ExportJointOf(int joint) const {
    return joint >= 0 && joint < static_cast<int>(export_of_joint_.size()) ? export_of_joint_[joint]
                                                                           : -1;
  }
  // The export joint of the chain that holds skeleton joint `joint`; -1 out of range.
  int ChainOf(int joint) const {
    return joint >= 0 && joint < static_cast<int>(chain_of_joint_.size()) ? chain_of_joint_[joint]
                                                                          : -1;
  }
  // Export joints without a parent (one for every skeleton this project reads).
  std::vector<int> Roots() const;

  // Per export joint, the world transform at the rest pose: identity rotation, world position.
  const std::vector<RigidTransformd>& rest() const { return rest_; }

  // Per export joint, the world transform in a frame from the skeleton's world_from_joint (e.g.
  // ComputeWorldFromJoint, then a prediction's world_from_model in front).
  std::vector<RigidTransformd> Pose(const std::vector<RigidTransformd>& world_from_joint) const;

  // parent^-1 * child for export joint `j` of `pose` (the world transform for a root): the
  // rotation a BVH channel or glTF node holds and the offset in the parent's rest axes (mm).
  RigidTransformd Local(const std::vector<RigidTransformd>& pose, int j) const;

 private:
  std::vector<ExportJoint> joints_;
  std::vector<int> export_of_joint_;
  std::vector<int> chain_of_joint_;
  std::vector<Eigen::Matrix3d> rest_rotation_;  // R_joint(rest) per export joint
  std::vector<RigidTransformd> rest_;
};

}  // namespace deepcap
