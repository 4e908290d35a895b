// Rigid transform y = R x + t, templated on the scalar. Name instances by their frames, e.g.
// `world_from_joint`, `cam_from_world`.
#pragma once

#include <Eigen/Core>

#include "core/rotation.h"

namespace deepcap {

template <typename T>
struct RigidTransform {
  Matrix3<T> rotation = Matrix3<T>::Identity();
  Vector3<T> translation = Vector3<T>::Zero();

  RigidTransform() = default;
  RigidTransform(const Matrix3<T>& r, const Vector3<T>& t) : rotation(r), translation(t) {}

  static RigidTransform Identity() { return RigidTransform(); }

  Vector3<T> operator*(const Vector3<T>& x) const { return rotation * x + translation; }

  // (this * other)(x) = this(other(x)).
  RigidTransform operator*(const RigidTransform& other) const {
    return RigidTransform(rotation * other.rotation, rotation * other.translation + translation);
  }

  RigidTransform Inverse() const {
    const Matrix3<T> rt = rotation.transpose();
    return RigidTransform(rt, -(rt * translation));
  }

  template <typename U>
  RigidTransform<U> Cast() const {
    return RigidTransform<U>(rotation.template cast<U>(), translation.template cast<U>());
  }

  Eigen::Matrix<T, 4, 4> ToMatrix() const {
    Eigen::Matrix<T, 4, 4> m = Eigen::Matrix<T, 4, 4>::Identity();
    m.template block<3, 3>(0, 0) = rotation;
    m.template block<3, 1>(0, 3) = translation;
    return m;
  }
};

using RigidTransformd = RigidTransform<double>;

}  // namespace deepcap
