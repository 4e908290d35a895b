#include "model/camera.h"

namespace deepcap {

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k;
  k << fx, skew, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

void Camera::SetK(const Eigen::Matrix3d& k) {
  fx = k(0, 0);
  skew = k(0, 1);
  cx = k(0, 2);
  fy = k(1, 1);
  cy = k(1, 2);
}

Eigen::Vector3d Camera::CenterInWorld() const {
  return -(cam_from_world.rotation.transpose() * cam_from_world.translation);
}

Eigen::Matrix<double, 2, 3> Camera::ProjectJacobian(const Eigen::Vector3d& point_in_world) const {
  const Eigen::Vector3d p = cam_from_world * point_in_world;
  const double iz = 1.0 / p[2];
  const double x = p[0] * iz, y = p[1] * iz;
  const double r2 = x * x + y * y;
  const double d = 1 + k1 * r2 + k2 * r2 * r2;
  const double dd = k1 + 2 * k2 * r2;  // d(d)/d(r2)
  Eigen::Matrix2d distortion;          // of (xd, yd) = d * (x, y)
  distortion << d + 2 * x * x * dd, 2 * x * y * dd, 2 * x * y * dd, d + 2 * y * y * dd;
  Eigen::Matrix<double, 2, 3> normalise;
  normalise << iz, 0, -x * iz, 0, iz, -y * iz;
  Eigen::Matrix2d k;
  k << fx, skew, 0, fy;
  return k * distortion * normalise * cam_from_world.rotation;
}

double Camera::Depth(const Eigen::Vector3d& point_in_world) const {
  return (cam_from_world * point_in_world)[2];
}

Eigen::Vector2d Camera::Unproject(const Eigen::Vector2d& pixel) const {
  const double yd = (pixel[1] - cy) / fy;
  const double xd = (pixel[0] - cx - skew * yd) / fx;
  double x = xd, y = yd;
  if (k1 != 0 || k2 != 0) {
    // Fixed-point iteration x = xd / d(r(x)); converges for moderate distortion.
    for (int it = 0; it < 20; ++it) {
      const double r2 = x * x + y * y;
      const double d = 1 + k1 * r2 + k2 * r2 * r2;
      x = xd / d;
      y = yd / d;
    }
  }
  return Eigen::Vector2d(x, y);
}

Eigen::Vector3d Camera::RayDirectionInWorld(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d n = Unproject(pixel);
  return (cam_from_world.rotation.transpose() * Eigen::Vector3d(n[0], n[1], 1.0)).normalized();
}

int Rig::Find(const std::string& name) const {
  for (size_t i = 0; i < cameras.size(); ++i) {
    if (cameras[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace deepcap
