// A synthetic camera rig for tests and benchmarks: a ring of cameras (1285 x 940, fx ~ 1500,
// mild radial distortion) looking at a target, y up.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "model/camera.h"
#include "model/studio_rig.h"

namespace deepcap::testing {

// Camera at `centre` looking at `target`, image y pointing along -up.
inline Camera LookAtCamera(const Eigen::Vector3d& centre, const Eigen::Vector3d& target,
                           const Eigen::Vector3d& up) {
  Camera camera = deepcap::LookAtCamera(centre, target, up, 1285, 940, 1500, 1497, 642.3, 469.6);
  camera.k1 = -0.08;
  camera.k2 = 0.02;
  return camera;
}

// `num_cameras` cameras on a ring of `radius` mm around `target` (y up), at varying heights.
inline Rig MakeRingRig(const Eigen::Vector3d& target, int num_cameras = 14,
                       double radius = 4000.0) {
  Rig rig;
  for (int c = 0; c < num_cameras; ++c) {
    const double angle = 2.0 * M_PI * c / num_cameras;
    const Eigen::Vector3d centre =
        target + Eigen::Vector3d(radius * std::sin(angle), 300.0 * std::cos(3.0 * angle) + 200.0,
                                 radius * std::cos(angle));
    rig.cameras.push_back(LookAtCamera(centre, target, Eigen::Vector3d::UnitY()));
    rig.cameras.back().name = "cam" + std::to_string(c);
  }
  return rig;
}

}  // namespace deepcap::testing
