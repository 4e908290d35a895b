// The pose DefNet trains under (Eq. 10): a frozen PoseNet's DOFs regressed from each training
// crop, posed in the model frame of the crop's camera (ModelFrameOfCamera) and placed by the
// global alignment layer with the rays of every training camera of the frame (the t PoseNet's
// own training loss uses). PoseNet is frozen, so the poses are computed once per crop, from the
// crop without augmentation, and kept in RUN/posenet_poses.bin (a killed run reuses them). With
// folds (PoseNet runs trained on parts of the frames), each crop is posed by one that did not
// train on its frame.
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

// Per item of `cache` (empty dofs for items without a crop), from the PoseNet run
// posenet_runs[run_of_item[i]] (run_of_item empty: every item from posenet_runs[0]);
// `observations` per cache frame.
std::vector<CropPose> PoseNetCropPoses(const std::vector<std::string>& posenet_runs,
                                       const std::vector<int>& run_of_item,
                                       const Character& character, const Rig& rig,
                                       const CropCache& cache,
                                       const std::vector<FrameObservations>& observations,
                                       const std::string& device, const std::string& file,
                                       std::ostream& progress);

// `dofs` with noise[j] added to DOF regressed[j], each clamped to its joint limits when it has
// them (DefNet's --pose_perturbation).
Eigen::VectorXd PerturbedDofs(const Skeleton& skeleton, const Eigen::VectorXd& dofs,
                              const std::vector<int>& regressed, const std::vector<double>& noise);

// Cross-fitted poses: for each frame number of `frames`, the first of the folds (PoseNet runs,
// given by the frame numbers each trained on) that did not train on it, so that DefNet trains
// under the errors PoseNet makes on frames it has not seen. Throws Error naming `flag` and the
// frame when every fold trained on it.
std::vector<int> HeldOutFoldOfFrames(const std::vector<int>& frames,
                                     const std::vector<std::vector<int>>& fold_training_frames,
                                     const std::string& flag);

}  // namespace deepcap
