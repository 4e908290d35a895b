// The pose PoseNet's head starts from (its bias), found without 3D labels: MVBL's pose stage
// (multi-view keypoints only, the supervision training itself uses) over evenly spaced training
// frames, averaged per DOF. The root chain's rotation (alpha, relative to the camera) stays at
// the rest value, which ModelFrameOfCamera stands upright facing the camera.
#pragma once

#include <ostream>
#include <vector>

#include "losses/observations.h"
#include "model/camera.h"
#include "model/character.h"

namespace deepcap {

// The mean over at most `max_frames` evenly spaced `frames` of the MVBL pose-stage DOFs (radians,
// all DOFs; root chain and prismatic DOFs at rest). Frames whose fit fails are left out; with
// none fitted, the rest pose. Writes one line to `progress`.
Eigen::VectorXd MeanTrainingPose(const Character& character, const Rig& rig,
                                 const std::vector<FrameObservations>& frames, int max_frames,
                                 std::ostream& progress);

}  // namespace deepcap
