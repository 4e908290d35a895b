// Skeletool motion files (`Skeletool Motion File V1.0`): per line `frameIdx dof_0 ... dof_{D-1}`.
#pragma once

#include <string>

#include "model/motion.h"

namespace deepcap {

// DOFs are radians or millimetres: no real pose has |value| near this (1 km, or 160000 turns),
// while 1e308 poses every mesh and marker as nan. The reader refuses values beyond it.
constexpr double kMaxMotionDofValue = 1e6;

// `expected_dofs` < 0 takes the count from the first frame and requires it on every line. Frame
// indices are distinct and >= 0, DOF values finite with |value| <= kMaxMotionDofValue; anything
// else is an Error naming the line.
Motion ReadSkeletoolMotion(const std::string& path, int expected_dofs = -1);
Motion ParseSkeletoolMotion(const std::string& name, std::string contents, int expected_dofs = -1);

// Full double precision, so a round trip is exact.
void WriteSkeletoolMotion(const std::string& path, const Motion& motion);

}  // namespace deepcap
