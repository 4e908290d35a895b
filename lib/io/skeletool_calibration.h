// Skeletool camera calibration files (`Skeletool Camera Calibration File V1.0`): per camera
// name, sensor (mm), size (px), animated, intrinsic and extrinsic 4x4 row-major (extrinsic is
// cam_from_world, t in mm), radial k (k1).
#pragma once

#include <string>

#include "model/camera.h"

namespace deepcap {

Rig ReadSkeletoolCalibration(const std::string& path);
Rig ParseSkeletoolCalibration(const std::string& name, std::string contents);
void WriteSkeletoolCalibration(const std::string& path, const Rig& rig);

}  // namespace deepcap
