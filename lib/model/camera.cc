#include "model/camera.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace deepcap {

std::vector<double> Camera::DistortionCoefficients() const {
  return {k1, k2, p1, p2, k3, k4, k5, k6};
}

void Camera::SetDistortionCoefficients(const std::vector<double>& c) {
  const size_t n = c.size();
  if (n != 0 && n != 4 && n != 5 && n != 8) {
    throw std::invalid_argument("expected 0, 4, 5 or 8 distortion coefficients, got " +
                                std::to_string(n));
  }
  double* fields[8] = {&k1, &k2, &p1, &p2, &k3, &k4, &k5, &k6};
  for (size_t i = 0; i < 8; ++i) *fields[i] = i < n ? c[i] : 0.0;
}

Eigen::Matrix2d Camera::DistortJacobian(double x, double y) const {
  const double r2 = x * x + y * y;
  const double a = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double b = 1 + r2 * (k4 + r2 * (k5 + r2 * k6));
  const double da = k1 + r2 * (2 * k2 + 3 * k3 * r2);  // d a / d r2
  const double db = k4 + r2 * (2 * k5 + 3 * k6 * r2);
  const double radial = a / b;
  const double dradial = (da * b - a * db) / (b * b);  // d radial / d r2
  Eigen::Matrix2d j;
  const double cross = 2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y;
  j << radial + 2 * x * x * dradial + 2 * p1 * y + 6 * p2 * x, cross, cross,
      radial + 2 * y * y * dradial + 6 * p1 * y + 2 * p2 * x;
  return j;
}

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
  const Eigen::Matrix2d distortion = DistortJacobian(x, y);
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
  const Eigen::Vector2d target(xd, yd);
  Eigen::Vector2d u = target;
  if (!HasDistortion()) return u;
  // Newton with step halving: the residual must shrink, so the solve stays on the branch nearest
  // the distorted point even where strong coefficients fold the model over.
  double error = (Distort(u[0], u[1]) - target).norm();
  for (int it = 0; it < 50 && error > 1e-12; ++it) {
    const Eigen::Vector2d step =
        DistortJacobian(u[0], u[1]).partialPivLu().solve(Distort(u[0], u[1]) - target);
    if (!step.allFinite()) break;
    double scale = 1.0;
    for (; scale > 1e-4; scale *= 0.5) {
      const Eigen::Vector2d trial = u - scale * step;
      const double trial_error = (Distort(trial[0], trial[1]) - target).norm();
      if (std::isfinite(trial_error) && trial_error < error) {
        u = trial;
        error = trial_error;
        break;
      }
    }
    if (scale <= 1e-4) break;
  }
  return u;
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
