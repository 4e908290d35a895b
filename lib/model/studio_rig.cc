#include "model/studio_rig.h"

#include <cmath>
#include <cstdio>

namespace deepcap {

Camera LookAtCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                    const Eigen::Vector3d& up, int width, int height, double fx, double fy,
                    double cx, double cy) {
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = fx;
  camera.fy = fy;
  camera.cx = cx;
  camera.cy = cy;
  // Rows of cam_from_world are the camera axes in world coordinates.
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d y = (z * z.dot(up) - up).normalized();
  const Eigen::Vector3d x = y.cross(z);
  camera.cam_from_world.rotation.row(0) = x.transpose();
  camera.cam_from_world.rotation.row(1) = y.transpose();
  camera.cam_from_world.rotation.row(2) = z.transpose();
  camera.cam_from_world.translation = -(camera.cam_from_world.rotation * eye);
  return camera;
}

Rig MakeStudioRig(const StudioRigOptions& options) {
  Rig rig;
  const int n = options.num_cameras;
  const int num_low = (n + 1) / 2, num_high = n / 2;
  const double cx = (options.width - 1) / 2.0 + options.cx_offset_px;
  const double cy = (options.height - 1) / 2.0 + options.cy_offset_px;
  for (int c = 0; c < n; ++c) {
    const bool high = c % 2 == 1;
    const int ring_size = high ? num_high : num_low;
    const double step = 2.0 * M_PI / ring_size;
    const double azimuth = step * (c / 2) + (high ? 0.5 * step : 0.0);
    const Eigen::Vector3d eye(options.target_in_world.x() + options.radius_mm * std::sin(azimuth),
                              high ? options.high_height_mm : options.low_height_mm,
                              options.target_in_world.z() + options.radius_mm * std::cos(azimuth));
    Camera camera = LookAtCamera(eye, options.target_in_world, Eigen::Vector3d::UnitY(),
                                 options.width, options.height, options.fx, options.fy, cx, cy);
    camera.k1 = options.k1;
    camera.k2 = options.k2;
    char name[16];
    std::snprintf(name, sizeof(name), "cam%02d", c);
    camera.name = name;
    rig.cameras.push_back(std::move(camera));
  }
  return rig;
}

}  // namespace deepcap
