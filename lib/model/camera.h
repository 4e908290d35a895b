// Pinhole camera with OpenCV's distortion model (radial k1 k2 k3, rational k4 k5 k6, tangential
// p1 p2; all zero = none), OpenCV conventions: world->camera rigid transform cam_from_world,
// pixel (0, 0) the centre of the top-left pixel, x right, y down.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/rigid_transform.h"

namespace deepcap {

struct Camera {
  std::string name;
  int width = 0;  // pixels
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0, skew = 0;
  // Distortion of normalised coordinates (x, y) = (X/Z, Y/Z), r2 = x^2 + y^2, as cv::projectPoints:
  //   x' = x (1 + k1 r2 + k2 r2^2 + k3 r2^3) / (1 + k4 r2 + k5 r2^2 + k6 r2^3)
  //        + 2 p1 x y + p2 (r2 + 2 x^2),   y' likewise with p1 (r2 + 2 y^2) + 2 p2 x y.
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0, k4 = 0, k5 = 0, k6 = 0;
  RigidTransformd cam_from_world;
  double sensor_width_mm = 0, sensor_height_mm = 0;  // informational (Skeletool)

  Eigen::Matrix3d K() const;
  void SetK(const Eigen::Matrix3d& k);
  // Camera centre o = -R^T t in world mm.
  Eigen::Vector3d CenterInWorld() const;

  bool HasDistortion() const {
    return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0 || k4 != 0 || k5 != 0 || k6 != 0;
  }
  // The 8 coefficients in OpenCV's order k1 k2 p1 p2 k3 k4 k5 k6.
  std::vector<double> DistortionCoefficients() const;
  // Sets them from 0, 4, 5 or 8 values in that order (throws std::invalid_argument otherwise).
  void SetDistortionCoefficients(const std::vector<double>& coefficients);

  // Distorted normalised coordinates of undistorted ones (the model above).
  template <typename T>
  Eigen::Matrix<T, 2, 1> Distort(const T& x, const T& y) const {
    const T r2 = x * x + y * y;
    const T a = T(1) + r2 * (T(k1) + r2 * (T(k2) + r2 * T(k3)));
    const T b = T(1) + r2 * (T(k4) + r2 * (T(k5) + r2 * T(k6)));
    const T radial = a / b, xy = x * y;
    return Eigen::Matrix<T, 2, 1>(x * radial + T(2 * p1) * xy + T(p2) * (r2 + T(2) * x * x),
                                  y * radial + T(p1) * (r2 + T(2) * y * y) + T(2 * p2) * xy);
  }
  // 2x2 Jacobian of Distort at (x, y).
  Eigen::Matrix2d DistortJacobian(double x, double y) const;

  // Pixel of a point in camera coordinates (z > 0 in front).
  template <typename T>
  Eigen::Matrix<T, 2, 1> ProjectFromCamera(const Vector3<T>& p) const {
    const Eigen::Matrix<T, 2, 1> d = Distort<T>(p[0] / p[2], p[1] / p[2]);
    return Eigen::Matrix<T, 2, 1>(T(fx) * d[0] + T(skew) * d[1] + T(cx), T(fy) * d[1] + T(cy));
  }

  template <typename T>
  Eigen::Matrix<T, 2, 1> Project(const Vector3<T>& point_in_world) const {
    const Vector3<T> p =
        cam_from_world.rotation.cast<T>() * point_in_world + cam_from_world.translation.cast<T>();
    return ProjectFromCamera(p);
  }

  // 2x3 Jacobian of Project at a world point (distortion included).
  Eigen::Matrix<double, 2, 3> ProjectJacobian(const Eigen::Vector3d& point_in_world) const;

  // Depth (z in the camera frame) of a world point.
  double Depth(const Eigen::Vector3d& point_in_world) const;

  // Normalised, undistorted image coordinates (x/z, y/z) of a pixel: Newton's method on Distort,
  // to 1e-12 (OpenCV's fixed-point undistortion diverges for strong k2 such as -7).
  Eigen::Vector2d Unproject(const Eigen::Vector2d& pixel) const;
  // Unit direction, in world coordinates, of the ray from the centre through a pixel.
  Eigen::Vector3d RayDirectionInWorld(const Eigen::Vector2d& pixel) const;
};

struct Rig {
  std::vector<Camera> cameras;

  int Size() const { return static_cast<int>(cameras.size()); }
  int Find(const std::string& name) const;
};

}  // namespace deepcap
