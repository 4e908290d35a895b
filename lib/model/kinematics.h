// Forward kinematics of a Skeleton, templated on the scalar (double or ceres::Jet); the one
// forward kinematics of the project. It lives in the model layer because readers need it (the
// marker convention is decided by posing the rest skeleton).
//   world_from_joint_j = world_from_joint_parent * Translate(offset_j * scale_j)
//                        * orientation_j * Motion_j(p_j),   p_j = sum_d w_dj * dof_d
// Motion is a rotation by p_j about the axis (revolute) or a translation p_j along it (prismatic).
#pragma once

#include <vector>

#include "core/rigid_transform.h"
#include "model/skeleton.h"

namespace deepcap {

// Joint parameters p (one per joint) from a DOF vector.
template <typename T>
void ComputeJointParameters(const Skeleton& skeleton, const T* dofs, T* params) {
  const auto& drivers = skeleton.drivers();
  for (int j = 0; j < skeleton.NumJoints(); ++j) {
    T p = T(0);
    for (const Skeleton::Driver& driver : drivers[j]) p += T(driver.weight) * dofs[driver.dof];
    params[j] = p;
  }
}

// world_from_joint for every joint. `world_from_joint` is resized; reuse it to avoid allocation.
template <typename T>
void ComputeWorldFromJoint(const Skeleton& skeleton, const T* dofs,
                           std::vector<RigidTransform<T>>* world_from_joint) {
  const int n = skeleton.NumJoints();
  world_from_joint->resize(n);
  const auto& drivers = skeleton.drivers();
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    T p = T(0);
    for (const Skeleton::Driver& driver : drivers[j]) p += T(driver.weight) * dofs[driver.dof];
    const Vector3<T> axis = joint.axis.cast<T>();
    Matrix3<T> rotation = joint.orientation.cast<T>();
    Vector3<T> translation = (joint.offset * joint.scale).cast<T>();
    if (joint.type == JointType::kRevolute) {
      rotation = rotation * RotationAboutUnitAxis<T>(axis, p);
    } else {
      translation += rotation * (axis * p);
    }
    RigidTransform<T>& out = (*world_from_joint)[j];
    if (joint.parent < 0) {
      out.rotation = rotation;
      out.translation = translation;
    } else {
      const RigidTransform<T>& parent = (*world_from_joint)[joint.parent];
      out.rotation = parent.rotation * rotation;
      out.translation = parent.rotation * translation + parent.translation;
    }
  }
}

template <typename T>
void JointPositions(const std::vector<RigidTransform<T>>& world_from_joint,
                    std::vector<Vector3<T>>* joints_in_world) {
  joints_in_world->resize(world_from_joint.size());
  for (size_t j = 0; j < world_from_joint.size(); ++j)
    (*joints_in_world)[j] = world_from_joint[j].translation;
}

template <typename T>
void MarkerPositions(const Skeleton& skeleton,
                     const std::vector<RigidTransform<T>>& world_from_joint,
                     std::vector<Vector3<T>>* markers_in_world) {
  markers_in_world->resize(skeleton.markers.size());
  for (size_t m = 0; m < skeleton.markers.size(); ++m) {
    const Marker& marker = skeleton.markers[m];
    (*markers_in_world)[m] = world_from_joint[marker.joint] * marker.offset.cast<T>();
  }
}

}  // namespace deepcap
