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
  const nlohmann::json run = ReadJsonFile(run_dir + "/run.json");
  if (run.value("net", "") != "posenet") throw Error(run_dir + "/run.json: expected a posenet run");
  const nlohmann::json& o = run.at("options");
  regressed_ = RegressedDofs(character.skeleton);
  if (run.at("regressed_dofs").get<std::vector<int>>() != regressed_)
    throw Error(run_dir + "/run.json: trained for another character");
  input_ = o.at("input");
  margin_ = o.at("crop_margin");
  network_->net = PoseNet(ParseResNetDepth(o.at("backbone")), o.at("width"),
                          std::vector<double>(regressed_.size(), 0.0));
  // A run still in training has no posenet.pt yet: its last checkpoint's model serves.
  checkpoint_iteration_ = LoadPoseNetRunWeights(run_dir, network_->net);
  network_->device = torch::Device(device);
  network_->net->to(network_->device);
  network_->net->eval();
}

PoseNetPredictor::~PoseNetPredictor() = default;

bool PoseNetPredictor::Predict(const Camera& camera, const cv::Mat& image, const cv::Mat& mask,
                               const std::vector<Eigen::Vector3d>& detections,
                               MonocularPose* pose) {
  auto start = std::chrono::steady_clock::now();
  CropBox box;
  if (!CropAroundDetections(detections, margin_, kMinKeypointConfidence, &box)) return false;
  const cv::Mat crop = CropImage(image, mask, box, input_);
  pose->crop_ms = MillisecondsSince(start);
  start = std::chrono::steady_clock::now();
  torch::NoGradGuard no_grad;
  const torch::Tensor out =
      network_->net->forward(CropToInput(crop).unsqueeze(0).to(network_->device))
          .to(torch::kCPU, torch::kDouble)
          .contiguous();
  pose->network_ms = MillisecondsSince(start);
  start = std::chrono::steady_clock::now();
  pose->dofs = character_.rest_dofs;
  const double* values = out.data_ptr<double>();
  for (size_t j = 0; j < regressed_.size(); ++j) pose->dofs[regressed_[j]] = values[j];
  pose->world_from_model = ModelFrameOfCamera(camera);
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(character_.skeleton, pose->dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d>& landmarks = pose->landmarks_in_world;
  LandmarkPositions(character_.skeleton, character_.landmarks, world_from_joint, &landmarks);
  for (Eigen::Vector3d& p : landmarks) p = pose->world_from_model * p;
  Rig single;
  single.cameras.push_back(camera);
  const GlobalAlignment alignment = GlobalAlignment::FromDetections(
      single, {detections}, character_.landmarks.Size(), kMinKeypointConfidence);
  pose->translation = alignment.Translation(landmarks);
  for (Eigen::Vector3d& p : landmarks) p += pose->translation;
  pose->vertices_in_world =
      PosedSurface(character_, nullptr, pose->dofs, Eigen::Vector3d::Zero(), {}, {});
  for (Eigen::Vector3d& v : pose->vertices_in_world)
    v = pose->world_from_model * v + pose->translation;
  pose->alignment_skinning_ms = MillisecondsSince(start);
  return true;
}

}  // namespace deepcap
