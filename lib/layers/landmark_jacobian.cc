#include "layers/landmark_jacobian.h"

#include <algorithm>
#include <map>
#include <string>

#include "core/error.h"

namespace deepcap {

LandmarkJacobian::LandmarkJacobian(const Skeleton& skeleton, const LandmarkSet& landmarks)
    : num_dofs_(skeleton.NumDofs()) {
  const int num_joints = skeleton.NumJoints();
  if (static_cast<int>(skeleton.drivers().size()) != num_joints) {
    throw Error("LandmarkJacobian: call Skeleton::Finalize() before building the Jacobian");
  }
  axes_.resize(num_joints);
  // Ancestors-or-self of every joint, built once (parents precede their children).
  std::vector<std::vector<int>> ancestors(num_joints);
  for (int j = 0; j < num_joints; ++j) {
    axes_[j] = skeleton.joints[j].axis;
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0) ancestors[j] = ancestors[parent];
    ancestors[j].push_back(j);
  }

  // How many landmarks each joint moves: a joint moves all landmarks when the count is M.
  std::vector<int> landmarks_moved(num_joints, 0);
  entry_begin_.push_back(0);
  for (int m = 0; m < landmarks.Size(); ++m) {
    const int joint = landmarks.landmarks[m].joint;
    if (joint < 0 || joint >= num_joints) {
      throw Error("LandmarkJacobian: landmark '" + landmarks.landmarks[m].name +
                  "' is attached to joint " + std::to_string(joint) + ", expected 0.." +
                  std::to_string(num_joints - 1));
    }
    std::map<int, std::vector<Term>> terms_by_dof;  // sorted by DOF
    for (int a : ancestors[joint]) {
      ++landmarks_moved[a];
      const bool revolute = skeleton.joints[a].type == JointType::kRevolute;
      for (const Skeleton::Driver& driver : skeleton.drivers()[a]) {
        if (driver.weight == 0.0) continue;  // e.g. Spine4_ry in the DDC spine twist
        terms_by_dof[driver.dof].push_back({a, driver.weight, revolute});
      }
    }
    for (const auto& [dof, terms] : terms_by_dof) {
      entries_.push_back({m, dof, static_cast<int>(terms_.size()), static_cast<int>(terms.size())});
      terms_.insert(terms_.end(), terms.begin(), terms.end());
    }
    entry_begin_.push_back(static_cast<int>(entries_.size()));
  }

  uniform_dofs_.assign(num_dofs_, true);
  for (int j = 0; j < num_joints; ++j) {
    const bool moves_all_alike =
        skeleton.joints[j].type == JointType::kPrismatic && landmarks_moved[j] == landmarks.Size();
    if (moves_all_alike) continue;
    for (const Skeleton::Driver& driver : skeleton.drivers()[j]) {
      if (driver.weight != 0.0) uniform_dofs_[driver.dof] = false;
    }
  }
}

void LandmarkJacobian::ComputeSparse(const std::vector<RigidTransformd>& world_from_joint,
                                     const std::vector<Eigen::Vector3d>& landmarks_in_world,
                                     Eigen::Matrix3Xd* columns) const {
  columns->resize(3, NumEntries());
  for (int e = 0; e < NumEntries(); ++e) {
    columns->col(e) = Column(e, world_from_joint, landmarks_in_world[entries_[e].landmark]);
  }
}

void LandmarkJacobian::Compute(const std::vector<RigidTransformd>& world_from_joint,
                               const std::vector<Eigen::Vector3d>& landmarks_in_world,
                               Eigen::MatrixXd* jacobian) const {
  if (jacobian->rows() != 3 * NumLandmarks() || jacobian->cols() != num_dofs_) {
    jacobian->setZero(3 * NumLandmarks(), num_dofs_);
  }
  for (int e = 0; e < NumEntries(); ++e) {
    const Entry& entry = entries_[e];
    jacobian->block<3, 1>(3 * entry.landmark, entry.dof) =
        Column(e, world_from_joint, landmarks_in_world[entry.landmark]);
  }
}

}  // namespace deepcap
