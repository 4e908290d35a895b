// Cameras for render tests and benchmarks: look-at placement and the DDC set-up (1285 x 940,
// f = 1500 px, 3500 mm from the mesh centre).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "model/camera.h"
#include "model/studio_rig.h"

namespace deepcap::testing {

// Camera at `eye` looking at `target`; image y points along -`up` (OpenCV: x right, y down).
inline Camera LookAtCamera(int width, int height, double focal_px, const Eigen::Vector3d& eye,
                           const Eigen::Vector3d& target,
                           const Eigen::Vector3d& up = Eigen::Vector3d::UnitY()) {
  return deepcap::LookAtCamera(eye, target, up, width, height, focal_px, focal_px,
                               (width - 1) / 2.0, (height - 1) / 2.0);
}

// The DDC camera: `angle` (radians) around the vertical axis through `centre`, 0 = on +z.
inline Camera DdcCamera(const Eigen::Vector3d& centre, double angle = 0.0,
                        double distance_mm = 3500.0) {
  const Eigen::Vector3d eye =
      centre + distance_mm * Eigen::Vector3d(std::sin(angle), 0.0, std::cos(angle));
  return LookAtCamera(1285, 940, 1500.0, eye, centre);
}

// `count` DDC cameras evenly on a ring around the mesh.
inline std::vector<Camera> DdcRing(const Eigen::Vector3d& centre, int count) {
  std::vector<Camera> cameras;
  for (int c = 0; c < count; ++c) {
    cameras.push_back(DdcCamera(centre, 2.0 * M_PI * c / count));
    cameras.back().name = "ring" + std::to_string(c);
  }
  return cameras;
}

}  // namespace deepcap::testing
