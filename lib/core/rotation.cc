#include "core/rotation.h"

#include <Eigen/Geometry>

namespace deepcap {

Eigen::Vector3d RotationMatrixToAxisAngle(const Eigen::Matrix3d& r) {
  // Via the quaternion, which is well conditioned at every angle.
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // first order
  const double angle = 2.0 * std::atan2(s, q.w());
  return v * (angle / s);
}

}  // namespace deepcap
