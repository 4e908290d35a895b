#include "learn/posenet_predictor.h"

#include <torch/torch.h>

#include <chrono>
#include <filesystem>

#include "core/error.h"
#include "core/stopwatch.h"
#include "io/json_util.h"
#include "layers/global_alignment.h"
#include "layers/posed_surface.h"
#include "learn/crop.h"
#include "learn/crop_poses.h"
#include "learn/posenet.h"
#include "learn/posenet_input.h"
#include "losses/observations.h"
#include "model/kinematics.h"

namespace deepcap {
struct PoseNetPredictor::Network {
  PoseNet net{nullptr};
  torch::Device device{torch::kCPU};
};

PoseNetPredictor::PoseNetPredictor(const Character& character, const std::string& run_dir,
                                   const std::string& device)
    : character_(character), network_(std::make_unique<Network>()) {
  PoseNetRun run = OpenPoseNetRun(run_dir, character.skeleton);
  regressed_ = run.regressed;
  input_ = run.input;
  margin_ = run.crop_margin;
  checkpoint_iteration_ = run.checkpoint_iteration;
  network_->net = run.net;
  network_->device = torch::Device(device);
  network_->net->to(network_->device);
  network_->net->eval();
}

PoseNetPredictor::~PoseNetPredictor() = default;

bool PoseNetPredictor::Predict(const Camera& camera, const cv::Mat& image, const cv::Mat& mask,
                               const std::vector<Eigen::Vector3d>& detections,
                               MonocularPose* pose) {
  if (!Crop(image, mask, detections, pose)) return false;
  Regress({pose});
  Place(camera, detections, pose);
  return true;
}

bool PoseNetPredictor::Crop(const cv::Mat& image, const cv::Mat& mask,
                            const std::vector<Eigen::Vector3d>& detections,
                            MonocularPose* pose) const {
  const auto start = std::chrono::steady_clock::now();
  CropBox box;
  if (!CropAroundDetections(detections, margin_, kMinKeypointConfidence, &box)) return false;
  pose->crop = CropImage(image, mask, box, input_);
  pose->crop_box = box;
  pose->crop_ms = MillisecondsSince(start);
  return true;
}

void PoseNetPredictor::Regress(const std::vector<MonocularPose*>& poses) {
  if (poses.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> inputs;
  for (const MonocularPose* pose : poses) inputs.push_back(CropToInput(pose->crop));
  const torch::Tensor out = network_->net->forward(torch::stack(inputs).to(network_->device))
                                .to(torch::kCPU, torch::kDouble)
                                .contiguous();
  const double ms = MillisecondsSince(start) / static_cast<double>(poses.size());
  const int width = static_cast<int>(out.size(1));
  for (size_t p = 0; p < poses.size(); ++p) {
    MonocularPose& pose = *poses[p];
    pose.network_ms = ms;
    pose.dofs = character_.rest_dofs;
    const double* values = out.data_ptr<double>() + p * width;
    for (size_t j = 0; j < regressed_.size(); ++j) pose.dofs[regressed_[j]] = values[j];
  }
}

void PoseNetPredictor::Place(const Camera& camera, const std::vector<Eigen::Vector3d>& detections,
                             MonocularPose* pose) const {
  const auto start = std::chrono::steady_clock::now();
  pose->world_from_model = ModelFrameOfCamera(camera);
  Rig single;
  single.cameras.push_back(camera);
  pose->translation = AlignedTranslation(character_, pose->dofs, pose->world_from_model, single,
                                         {detections}, &pose->landmarks_in_world);
  pose->vertices_in_world =
      PosedSurface(character_, nullptr, pose->dofs, Eigen::Vector3d::Zero(), {}, {});
  for (Eigen::Vector3d& v : pose->vertices_in_world)
    v = pose->world_from_model * v + pose->translation;
  pose->alignment_skinning_ms = MillisecondsSince(start);
}

}  // namespace deepcap
