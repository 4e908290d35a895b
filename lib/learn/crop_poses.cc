#include "learn/crop_poses.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "layers/global_alignment.h"
#include "learn/posenet.h"
#include "learn/posenet_input.h"
#include "model/kinematics.h"

namespace deepcap {

Eigen::Vector3d AlignedTranslation(const Character& character, const Eigen::VectorXd& dofs,
                                   const RigidTransformd& world_from_model, const Rig& rig,
                                   const std::vector<std::vector<Eigen::Vector3d>>& keypoints,
                                   std::vector<Eigen::Vector3d>* landmarks_in_world) {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(character.skeleton, dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d> landmarks;
  LandmarkPositions(character.skeleton, character.landmarks, world_from_joint, &landmarks);
  for (Eigen::Vector3d& p : landmarks) p = world_from_model * p;
  const GlobalAlignment alignment = GlobalAlignment::FromDetections(
      rig, keypoints, character.landmarks.Size(), kMinKeypointConfidence);
  const Eigen::Vector3d t = alignment.Translation(landmarks);
  if (landmarks_in_world) {
    for (Eigen::Vector3d& p : landmarks) p += t;
    *landmarks_in_world = std::move(landmarks);
  }
  return t;
}

std::vector<CropPose> PoseNetCropPoses(const std::vector<std::string>& posenet_runs,
                                       const std::vector<int>& run_of_item,
                                       const Character& character, const Rig& rig,
                                       const CropCache& cache,
                                       const std::vector<FrameObservations>& observations,
                                       const std::string& device, const std::string& file,
                                       std::ostream& progress) {
  const int dofs = character.skeleton.NumDofs();
  const size_t n = cache.items.size();
  std::vector<CropPose> poses(n);
  const size_t values = n * (dofs + 3);
  if (std::filesystem::exists(file) && std::filesystem::file_size(file) == values * 8) {
    std::vector<double> data(values);
    std::ifstream in(file, std::ios::binary);
    in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(values * 8));
    if (!in) throw Error(file + ": cannot read the PoseNet poses");
    for (int i : cache.valid) {
      const double* row = data.data() + static_cast<size_t>(i) * (dofs + 3);
      poses[i].dofs = Eigen::Map<const Eigen::VectorXd>(row, dofs);
      poses[i].translation = Eigen::Map<const Eigen::Vector3d>(row + dofs);
    }
    return poses;
  }
  const torch::Device on(device);
  torch::NoGradGuard no_grad;
  const auto start = std::chrono::steady_clock::now();
  size_t done = 0;
  for (size_t r = 0; r < posenet_runs.size(); ++r) {
    std::vector<int> items;  // valid items this run poses
    for (int i : cache.valid)
      if (run_of_item.empty() ? r == 0 : run_of_item[i] == static_cast<int>(r)) items.push_back(i);
    if (items.empty()) continue;
    PoseNetRun run = OpenPoseNetRun(posenet_runs[r], character.skeleton);
    if (run.input != cache.size)
      throw Error(posenet_runs[r] + ": PoseNet takes " + std::to_string(run.input) +
                  " px crops, this run's are " + std::to_string(cache.size) + " px");
    run.net->to(on);
    const size_t batch = 64;
    for (size_t begin = 0; begin < items.size(); begin += batch) {
      const size_t end = std::min(items.size(), begin + batch);
      std::vector<torch::Tensor> images;
      for (size_t v = begin; v < end; ++v) images.push_back(CropToInput(cache.Crop(items[v])));
      const torch::Tensor out = run.net->forward(torch::stack(images).to(on))
                                    .to(torch::kCPU, torch::kDouble)
                                    .contiguous();
      const double* o = out.data_ptr<double>();
      for (size_t v = begin; v < end; ++v) {
        const CropItem& item = cache.items[items[v]];
        CropPose& pose = poses[items[v]];
        pose.dofs = character.rest_dofs;
        for (size_t j = 0; j < run.regressed.size(); ++j)
          pose.dofs[run.regressed[j]] = o[(v - begin) * run.regressed.size() + j];
        pose.translation =
            AlignedTranslation(character, pose.dofs, ModelFrameOfCamera(rig.cameras[item.camera]),
                               rig, observations[item.frame_index].keypoints);
      }
      done += end - begin;
      const double elapsed = SecondsSince(start);
      if (end == items.size() || (begin / batch) % 20 == 0)
        progress << "posenet poses: " << done << "/" << cache.valid.size() << " crops, ETA "
                 << static_cast<int>(elapsed / done * (cache.valid.size() - done)) << " s\n";
    }
  }
  std::vector<double> data(values, 0.0);
  for (int i : cache.valid) {
    double* row = data.data() + static_cast<size_t>(i) * (dofs + 3);
    Eigen::Map<Eigen::VectorXd>(row, dofs) = poses[i].dofs;
    Eigen::Map<Eigen::Vector3d>(row + dofs) = poses[i].translation;
  }
  WriteFileAtomically(file, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(values * 8));
  });
  return poses;
}

std::vector<int> HeldOutFoldOfFrames(const std::vector<int>& frames,
                                     const std::vector<std::vector<int>>& fold_training_frames,
                                     const std::string& flag) {
  std::vector<int> folds;
  for (int frame : frames) {
    int fold = -1;
    for (size_t k = 0; k < fold_training_frames.size() && fold < 0; ++k) {
      const std::vector<int>& trained = fold_training_frames[k];
      if (std::find(trained.begin(), trained.end(), frame) == trained.end())
        fold = static_cast<int>(k);
    }
    if (fold < 0)
      throw Error(flag + ": every fold trained on frame " + std::to_string(frame) +
                  "; expected folds that each leave out some frames, every frame by one");
    folds.push_back(fold);
  }
  return folds;
}

Eigen::VectorXd PerturbedDofs(const Skeleton& skeleton, const Eigen::VectorXd& dofs,
                              const std::vector<int>& regressed, const std::vector<double>& noise) {
  if (noise.size() != regressed.size())
    throw Error("PerturbedDofs: expected one noise value per regressed DOF");
  Eigen::VectorXd out = dofs;
  for (size_t j = 0; j < regressed.size(); ++j) {
    const Dof& dof = skeleton.dofs.at(regressed[j]);
    double& x = out[regressed[j]];
    x += noise[j];
    if (dof.has_limits) x = std::clamp(x, dof.lower, dof.upper);
  }
  return out;
}

}  // namespace deepcap
