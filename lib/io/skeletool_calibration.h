// Skeletool camera calibration files (`Skeletool Camera Calibration File V1.0`): per camera
// name, sensor (mm), size (px), animated, intrinsic and extrinsic 4x4 row-major (extrinsic is
// cam_from_world, t in mm), radial k (k1; deepcap also writes k2), and deepcap's extension
// `distortion k1 k2 p1 p2 k3 k4 k5 k6` (written only when a term beyond k1, k2 is set).
// The reader refuses, naming the line: a non-finite number, fx or fy <= 0, and a distortion
// coefficient beyond +-1e6.
#pragma once

#include <string>

#include "model/camera.h"

namespace deepcap {

Rig ReadSkeletoolCalibration(const std::string& path);
Rig ParseSkeletoolCalibration(const std::string& name, std::string contents);
void WriteSkeletoolCalibration(const std::string& path, const Rig& rig);

}  // namespace deepcap
