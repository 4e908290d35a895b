// Unit quaternions stored as (w, x, y, z), templated on the scalar. Eigen::Quaternion is avoided
// in templated code because its storage order (x, y, z, w) differs from the papers'.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "core/rotation.h"

namespace deepcap {

template <typename T>
using Quaternion = Eigen::Matrix<T, 4, 1>;  // (w, x, y, z)

template <typename T>
Quaternion<T> QuaternionIdentity() {
  return Quaternion<T>(T(1), T(0), T(0), T(0));
}

template <typename T>
Quaternion<T> QuaternionMultiply(const Quaternion<T>& a, const Quaternion<T>& b) {
  return Quaternion<T>(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                       a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                       a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
                       a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}

template <typename T>
Quaternion<T> QuaternionConjugate(const Quaternion<T>& q) {
  return Quaternion<T>(q[0], -q[1], -q[2], -q[3]);
}

template <typename T>
Quaternion<T> QuaternionFromAxisAngle(const Vector3<T>& unit_axis, const T& angle) {
  using std::cos;
  using std::sin;
  const T s = sin(angle / T(2));
  return Quaternion<T>(cos(angle / T(2)), unit_axis[0] * s, unit_axis[1] * s, unit_axis[2] * s);
}

// Rotation matrix of a unit quaternion.
template <typename T>
Matrix3<T> QuaternionToRotationMatrix(const Quaternion<T>& q) {
  const T w = q[0], x = q[1], y = q[2], z = q[3];
  Matrix3<T> r;
  r << T(1) - T(2) * (y * y + z * z), T(2) * (x * y - w * z), T(2) * (x * z + w * y),
      T(2) * (x * y + w * z), T(1) - T(2) * (x * x + z * z), T(2) * (y * z - w * x),
      T(2) * (x * z - w * y), T(2) * (y * z + w * x), T(1) - T(2) * (x * x + y * y);
  return r;
}

// Quaternion of a rotation matrix (Shepperd's method: pick the largest diagonal term).
template <typename T>
Quaternion<T> RotationMatrixToQuaternion(const Matrix3<T>& r) {
  using std::sqrt;
  const T trace = r(0, 0) + r(1, 1) + r(2, 2);
  Quaternion<T> q;
  if (trace > r(0, 0) && trace > r(1, 1) && trace > r(2, 2)) {
    const T s = sqrt(trace + T(1)) * T(2);
    q << s / T(4), (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s;
  } else if (r(0, 0) > r(1, 1) && r(0, 0) > r(2, 2)) {
    const T s = sqrt(T(1) + r(0, 0) - r(1, 1) - r(2, 2)) * T(2);
    q << (r(2, 1) - r(1, 2)) / s, s / T(4), (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) > r(2, 2)) {
    const T s = sqrt(T(1) + r(1, 1) - r(0, 0) - r(2, 2)) * T(2);
    q << (r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, s / T(4), (r(1, 2) + r(2, 1)) / s;
  } else {
    const T s = sqrt(T(1) + r(2, 2) - r(0, 0) - r(1, 1)) * T(2);
    q << (r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, s / T(4);
  }
  return q;
}

// Rotates a point by a unit quaternion: v + 2w(u x v) + 2u x (u x v).
template <typename T>
Vector3<T> QuaternionRotatePoint(const Quaternion<T>& q, const Vector3<T>& v) {
  const Vector3<T> u(q[1], q[2], q[3]);
  const Vector3<T> uv = u.cross(v);
  return v + T(2) * (q[0] * uv + u.cross(uv));
}

}  // namespace deepcap
