// Pinhole camera with optional radial distortion (k1, k2), OpenCV conventions: world->camera
// rigid transform cam_from_world, pixel (0, 0) the centre of the top-left pixel, x right, y down.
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
  double k1 = 0, k2 = 0;  // radial distortion on normalised coordinates
  RigidTransformd cam_from_world;
  double sensor_width_mm = 0, sensor_height_mm = 0;  // informational (Skeletool)

  Eigen::Matrix3d K() const;
  void SetK(const Eigen::Matrix3d& k);
  // Camera centre o = -R^T t in world mm.
  Eigen::Vector3d CenterInWorld() const;

  // Pixel of a point in camera coordinates (z > 0 in front).
  template <typename T>
  Eigen::Matrix<T, 2, 1> ProjectFromCamera(const Vector3<T>& p) const {
    const T x = p[0] / p[2], y = p[1] / p[2];
    const T r2 = x * x + y * y;
    const T d = T(1) + T(k1) * r2 + T(k2) * r2 * r2;
    const T xd = x * d, yd = y * d;
    return Eigen::Matrix<T, 2, 1>(T(fx) * xd + T(skew) * yd + T(cx), T(fy) * yd + T(cy));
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

  // Normalised, undistorted image coordinates (x/z, y/z) of a pixel (iterative undistortion).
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
