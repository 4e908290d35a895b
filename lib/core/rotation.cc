#include "core/rotation.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace deepcap {

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& covariance) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) flip(2, 2) = -1.0;
  return svd.matrixU() * flip * svd.matrixV().transpose();
}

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

void EulerZYXDerivatives(const double* euler, Eigen::Matrix3d derivatives[3]) {
  const Eigen::Matrix3d rx = RotationX(euler[0]), ry = RotationY(euler[1]),
                        rz = RotationZ(euler[2]);
  // d/da Rx(a) = Rx(a) [e_x]_x, and likewise for y and z.
  Eigen::Matrix3d kx, ky, kz;
  kx << 0, 0, 0, 0, 0, -1, 0, 1, 0;
  ky << 0, 0, 1, 0, 0, 0, -1, 0, 0;
  kz << 0, -1, 0, 1, 0, 0, 0, 0, 0;
  derivatives[0] = rz * ry * rx * kx;
  derivatives[1] = rz * ry * ky * rx;
  derivatives[2] = rz * kz * ry * rx;
}

}  // namespace deepcap
