// The pose DefNet trains under (Eq. 10): a frozen PoseNet's DOFs regressed from each training
// crop, posed in the model frame of the crop's camera (ModelFrameOfCamera) and placed by the
// global alignment layer with the rays of every training camera of the frame (the t PoseNet's
// own training loss uses). PoseNet is frozen, so the poses are computed once per crop, from the
// crop without augmentation, and kept in RUN/posenet_poses.bin (a killed run reuses them).
// This header keeps torch out of its includes.
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <string>
#include <vector>

#include "core/rigid_transform.h"
#include "learn/crop_cache.h"
#include "losses/observations.h"
#include "model/camera.h"
#include "model/character.h"

namespace deepcap {

// t of the global alignment (layers/global_alignment.h) for the character at `dofs` in
// `world_from_model`, from the detections keypoints[c][m] of `rig`'s cameras; the world
// landmarks (with t) go to `landmarks_in_world` when it is not null.
Eigen::Vector3d AlignedTranslation(const Character& character, const Eigen::VectorXd& dofs,
                                   const RigidTransformd& world_from_model, const Rig& rig,
                                   const std::vector<std::vector<Eigen::Vector3d>>& keypoints,
                                   std::vector<Eigen::Vector3d>* landmarks_in_world = nullptr);

struct CropPose {
  Eigen::VectorXd dofs;  // all DOFs: PoseNet's outputs, the rest values for the others
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // t, world mm
};

// Per item of `cache` (empty dofs for items without a crop); `observations` per cache frame.
std::vector<CropPose> PoseNetCropPoses(const std::string& posenet_run, const Character& character,
                                       const Rig& rig, const CropCache& cache,
                                       const std::vector<FrameObservations>& observations,
                                       const std::string& device, const std::string& file,
                                       std::ostream& progress);

}  // namespace deepcap
