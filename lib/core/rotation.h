// Rotations templated on the scalar so that double and ceres::Jet both work. Angles in radians.
// Euler angles follow the original system: euler = (a, b, c) about (x, y, z) and
// R = Rz(c) * Ry(b) * Rx(a).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace deepcap {

template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;

template <typename T>
Matrix3<T> RotationX(const T& a) {
  using std::cos;
  using std::sin;
  const T c = cos(a), s = sin(a);
  Matrix3<T> r;
  r << T(1), T(0), T(0), T(0), c, -s, T(0), s, c;
  return r;
}

template <typename T>
Matrix3<T> RotationY(const T& a) {
  using std::cos;
  using std::sin;
  const T c = cos(a), s = sin(a);
  Matrix3<T> r;
  r << c, T(0), s, T(0), T(1), T(0), -s, T(0), c;
  return r;
}

template <typename T>
Matrix3<T> RotationZ(const T& a) {
  using std::cos;
  using std::sin;
  const T c = cos(a), s = sin(a);
  Matrix3<T> r;
  r << c, -s, T(0), s, c, T(0), T(0), T(0), T(1);
  return r;
}

// R = Rz(euler[2]) * Ry(euler[1]) * Rx(euler[0]), written out to avoid two matrix products.
template <typename T>
Matrix3<T> EulerZYXToRotationMatrix(const T* euler) {
  using std::cos;
  using std::sin;
  const T ca = cos(euler[0]), sa = sin(euler[0]);
  const T cb = cos(euler[1]), sb = sin(euler[1]);
  const T cc = cos(euler[2]), sc = sin(euler[2]);
  Matrix3<T> r;
  r(0, 0) = cc * cb;
  r(0, 1) = cc * sb * sa - sc * ca;
  r(0, 2) = cc * sb * ca + sc * sa;
  r(1, 0) = sc * cb;
  r(1, 1) = sc * sb * sa + cc * ca;
  r(1, 2) = sc * sb * ca - cc * sa;
  r(2, 0) = -sb;
  r(2, 1) = cb * sa;
  r(2, 2) = cb * ca;
  return r;
}

// dR/da, dR/db, dR/dc of R = EulerZYXToRotationMatrix((a, b, c)) = Rz(c) Ry(b) Rx(a): the
// analytic Jacobians of the embedded graph's node rotations use them.
void EulerZYXDerivatives(const double* euler, Eigen::Matrix3d derivatives[3]);

// The proper rotation R maximising trace(R^T covariance), for covariance = sum_i w_i to_i from_i^T:
// the one that best maps the from_i onto the to_i (Kabsch; the weakest axis flipped when the best
// orthogonal map would be a reflection).
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& covariance);

// Inverse of EulerZYXToRotationMatrix with b in [-pi/2, pi/2]; at gimbal lock a is set to 0.
inline Eigen::Vector3d RotationMatrixToEulerZYX(const Eigen::Matrix3d& r) {
  const double sb = -r(2, 0);
  const double cb = std::hypot(r(0, 0), r(1, 0));
  if (cb < 1e-12) {
    const double b = sb > 0 ? M_PI / 2 : -M_PI / 2;
    const double c = std::atan2(-r(0, 1), r(1, 1));
    return Eigen::Vector3d(0.0, b, c);
  }
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), std::atan2(sb, cb),
                         std::atan2(r(1, 0), r(0, 0)));
}

// Rotation by `angle` about a unit axis (Rodrigues).
template <typename T>
Matrix3<T> RotationAboutUnitAxis(const Vector3<T>& axis, const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle), v = T(1) - c;
  const T x = axis[0], y = axis[1], z = axis[2];
  Matrix3<T> r;
  r << c + x * x * v, x * y * v - z * s, x * z * v + y * s,  //
      y * x * v + z * s, c + y * y * v, y * z * v - x * s,   //
      z * x * v - y * s, z * y * v + x * s, c + z * z * v;
  return r;
}

// Axis-angle vector (direction = axis, norm = angle) to a rotation matrix. Near zero the first
// order expansion keeps derivatives exact for Jets.
template <typename T>
Matrix3<T> AxisAngleToRotationMatrix(const Vector3<T>& w) {
  using std::sqrt;
  const T theta2 = w.squaredNorm();
  if (theta2 > T(std::numeric_limits<double>::epsilon())) {
    const T theta = sqrt(theta2);
    return RotationAboutUnitAxis<T>(w / theta, theta);
  }
  Matrix3<T> r;
  r << T(1), -w[2], w[1], w[2], T(1), -w[0], -w[1], w[0], T(1);
  return r;
}

// Rotation matrix to axis-angle (double), robust near 0 and pi.
Eigen::Vector3d RotationMatrixToAxisAngle(const Eigen::Matrix3d& r);

}  // namespace deepcap
