// Landmark files (JSON), documented in datasets/characters/README.md:
// {"landmarks": [{"name": "head_top", "joint": "HeadEE" | "marker": "...", "offset": [x, y, z],
//                 "openpose": 0 | null, "eval14": true}, ...]}
// offset in mm in the joint's frame (added to the marker when given). Instead of "offset" an entry
// may give "rest_position": [x, y, z], the landmark's world position (mm) at the character's rest
// pose, converted to an offset with the rest pose's forward kinematics (needs `rest_dofs`).
#pragma once

#include <string>

#include "model/landmarks.h"
#include "model/skeleton.h"

namespace deepcap {

LandmarkSet ReadLandmarks(const std::string& path, const Skeleton& skeleton,
                          const Eigen::VectorXd* rest_dofs = nullptr);
LandmarkSet ParseLandmarks(const std::string& name, const std::string& contents,
                           const Skeleton& skeleton, const Eigen::VectorXd* rest_dofs = nullptr);
void WriteLandmarks(const std::string& path, const LandmarkSet& set, const Skeleton& skeleton);

}  // namespace deepcap
