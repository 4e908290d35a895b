#include "learn/posenet_inference.h"

#include <torch/torch.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/frame_selection.h"
#include "io/character_io.h"
#include "io/json_util.h"
#include "io/points_json.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "io/skeletool_motion.h"
#include "layers/global_alignment.h"
#include "layers/posed_surface.h"
#include "learn/crop.h"
#include "learn/posenet.h"
#include "learn/posenet_input.h"
#include "losses/observations.h"
#include "model/kinematics.h"

namespace deepcap {
namespace {

double Milliseconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

void InferPoseNet(const PoseNetInferenceOptions& options, std::ostream& progress) {
  if (options.run.empty() || options.dataset.empty() || options.out.empty())
    throw Error("infer: expected --run, --dataset and --out");
  const nlohmann::json run = ReadJsonFile(options.run + "/run.json");
  if (run.value("net", "") != "posenet")
    throw Error(options.run + "/run.json: expected a posenet run");
  const nlohmann::json& o = run.at("options");
  torch::set_num_threads(options.threads > 0
                             ? options.threads
                             : std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  const torch::Device device(options.device);
  const Sequence sequence = Sequence::Open(options.dataset);
  int camera = 0;
  if (!options.input_camera.empty()) {
    const auto& names = sequence.info().cameras;
    const auto it = std::find(names.begin(), names.end(), options.input_camera);
    if (it == names.end())
      throw Error("--input_camera: no camera '" + options.input_camera + "' in " + options.dataset);
    camera = static_cast<int>(it - names.begin());
  }
  CharacterOptions character_options;
  character_options.landmarks_path = sequence.LandmarksPath();
  const Character character = LoadCharacter(sequence.CharacterPath(), character_options);
  const std::vector<int> regressed = RegressedDofs(character.skeleton);
  if (run.at("regressed_dofs").get<std::vector<int>>() != regressed)
    throw Error(options.run + "/run.json: trained for another character");
  PoseNet net(ParseResNetDepth(o.at("backbone")), o.at("width"),
              std::vector<double>(regressed.size(), 0.0));
  torch::load(net, options.run + "/posenet.pt");
  net->to(device);
  net->eval();
  torch::NoGradGuard no_grad;
  const int input = o.at("input");
  const double margin = o.at("crop_margin");
  const Camera& cam = sequence.rig().cameras[camera];
  Rig single;
  single.cameras.push_back(cam);
  const RigidTransformd world_from_model = ModelFrameOfCamera(cam);

  std::vector<int> frames;
  const std::vector<int>& all = sequence.info().frames;
  for (int i : ParseFrameSelection(options.frames, static_cast<int>(all.size())))
    frames.push_back(all[i]);
  FramePoints landmarks_out;
  MeshSequence meshes;
  Motion motion;
  motion.fps = sequence.info().fps;
  nlohmann::json per_frame = nlohmann::json::object(), skipped = nlohmann::json::array();
  std::vector<RigidTransformd> world_from_joint;
  std::vector<Eigen::Vector3d> landmarks;
  for (size_t f = 0; f < frames.size(); ++f) {
    const int frame = frames[f];
    auto start = std::chrono::steady_clock::now();
    const std::vector<Eigen::Vector3d> detections = sequence.ReadLandmarkDetections(
        camera, frame, character.landmarks, -1, MissingKeypoints::kNoDetection);
    CropBox box;
    if (!CropAroundDetections(detections, margin, kMinKeypointConfidence, &box)) {
      skipped.push_back(frame);
      continue;
    }
    const bool masked = std::filesystem::exists(sequence.MaskPath(camera, frame));
    const cv::Mat crop =
        CropImage(sequence.ReadImage(camera, frame),
                  masked ? sequence.ReadMask(camera, frame) : cv::Mat(), box, input);
    const double crop_ms = Milliseconds(start);
    start = std::chrono::steady_clock::now();
    const torch::Tensor out =
        net->forward(CropToInput(crop).unsqueeze(0).to(device)).to(torch::kCPU, torch::kDouble);
    const double network_ms = Milliseconds(start);
    start = std::chrono::steady_clock::now();
    Eigen::VectorXd dofs = character.rest_dofs;
    for (size_t j = 0; j < regressed.size(); ++j) dofs[regressed[j]] = out[0][j].item<double>();
    ComputeWorldFromJoint(character.skeleton, dofs.data(), &world_from_joint);
    LandmarkPositions(character.skeleton, character.landmarks, world_from_joint, &landmarks);
    for (Eigen::Vector3d& p : landmarks) p = world_from_model * p;
    const GlobalAlignment alignment = GlobalAlignment::FromDetections(
        single, {detections}, character.landmarks.Size(), kMinKeypointConfidence);
    const Eigen::Vector3d t = alignment.Translation(landmarks);
    NamedPoints& named = landmarks_out[frame];
    for (int m = 0; m < character.landmarks.Size(); ++m)
      named.emplace_back(character.landmarks.landmarks[m].name, landmarks[m] + t);
    std::vector<Eigen::Vector3d> vertices =
        PosedSurface(character, nullptr, dofs, Eigen::Vector3d::Zero(), {}, {});
    for (Eigen::Vector3d& v : vertices) v = world_from_model * v + t;
    meshes.frame_ids.push_back(frame);
    meshes.frames.push_back(std::move(vertices));
    motion.frame_ids.push_back(frame);
    motion.frames.push_back(dofs);
    const double alignment_ms = Milliseconds(start);
    per_frame[std::to_string(frame)] = {{"crop_ms", crop_ms},
                                        {"network_ms", network_ms},
                                        {"alignment_skinning_ms", alignment_ms},
                                        {"translation", {t.x(), t.y(), t.z()}}};
    if ((f + 1) % 20 == 0 || f + 1 == frames.size())
      progress << "infer: " << f + 1 << "/" << frames.size() << " frames\n";
  }
  std::filesystem::create_directories(options.out);
  const Eigen::Matrix3d& r = world_from_model.rotation;
  WriteFramePoints(options.out + "/landmarks3d.json", landmarks_out);
  WriteSkeletoolMeshes(options.out + "/meshes.meshes", meshes);
  WriteSkeletoolMotion(options.out + "/motion.motion", motion);
  WriteJsonFile(
      options.out + "/report.json",
      {{"format", "deepcap infer v1"},
       {"run", options.run},
       {"dataset", options.dataset},
       {"input_camera", cam.name},
       {"world_from_model_rotation",
        {{r(0, 0), r(0, 1), r(0, 2)}, {r(1, 0), r(1, 1), r(1, 2)}, {r(2, 0), r(2, 1), r(2, 2)}}},
       {"frames", per_frame},
       {"skipped_frames", skipped}});
}

}  // namespace deepcap
