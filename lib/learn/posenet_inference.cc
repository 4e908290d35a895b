#include "learn/posenet_inference.h"

#include <torch/torch.h>

#include <algorithm>

#include <chrono>
#include <filesystem>
#include <thread>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/frame_selection.h"
#include "core/heap_reuse.h"
#include "core/stopwatch.h"
#include "io/character_io.h"
#include "io/deformation_io.h"
#include "io/json_util.h"
#include "io/points_json.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "io/skeletool_motion.h"
#include "layers/temporal_smoothing.h"
#include "learn/defnet_predictor.h"
#include "learn/posenet_predictor.h"
#include "losses/observations.h"

namespace deepcap {
namespace {

bool IsFinite(const MonocularPose& pose) {
  bool finite = pose.dofs.allFinite() && pose.translation.allFinite();
  for (const std::vector<Eigen::Vector3d>* points :
       {&pose.landmarks_in_world, &pose.vertices_in_world})
    for (const Eigen::Vector3d& p : *points) finite &= p.allFinite();
  return finite;
}

}  // namespace

void InferPoseNet(const PoseNetInferenceOptions& options, std::ostream& progress) {
  if (options.run.empty() || options.dataset.empty() || options.out.empty())
    throw Error("infer: expected --run, --dataset and --out");
  const Sequence sequence = Sequence::Open(options.dataset);
  int camera = 0;
  if (!options.input_camera.empty()) {
    const auto& names = sequence.info().cameras;
    const auto it = std::find(names.begin(), names.end(), options.input_camera);
    if (it == names.end())
      throw Error("--input_camera: no camera '" + options.input_camera + "' in " + options.dataset);
    camera = static_cast<int>(it - names.begin());
  }
  KeepFreedHeapForReuse();
  torch::set_num_threads(options.threads > 0
                             ? options.threads
                             : std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  CharacterOptions character_options;
  character_options.landmarks_path = sequence.LandmarksPath();
  const Character character = LoadCharacter(sequence.CharacterPath(), character_options);
  PoseNetPredictor predictor(character, options.run, options.device);
  if (predictor.checkpoint_iteration() >= 0)
    progress << "infer: " << options.run << " has no posenet.pt yet; using its checkpoint at "
             << "iteration " << predictor.checkpoint_iteration() << "\n";
  std::unique_ptr<DefNetPredictor> defnet;
  if (!options.defnet.empty()) {
    defnet = std::make_unique<DefNetPredictor>(character, options.defnet, options.device);
    if (defnet->input() != predictor.input() || defnet->crop_margin() != predictor.crop_margin())
      throw Error(options.defnet + "/run.json: DefNet takes other crops than " + options.run +
                  "'s PoseNet (size and margin must match)");
    if (defnet->checkpoint_iteration() >= 0)
      progress << "infer: " << options.defnet << " has no defnet.pt yet; using its checkpoint at "
               << "iteration " << defnet->checkpoint_iteration() << "\n";
  }
  DeformationSequence deformation;
  if (defnet) deformation.num_nodes = defnet->graph().NumNodes();
  const Camera& cam = sequence.rig().cameras[camera];
  const RigidTransformd world_from_model = ModelFrameOfCamera(cam);

  const std::vector<int> frames = SelectFrameNumbers(options.frames, sequence.info().frames);
  // Per frame, the prediction from its own crop, when there is one.
  struct FramePrediction {
    bool predicted = false;
    MonocularPose pose;
    NodeDeformation deformation;
    nlohmann::json report = nlohmann::json::object();
  };
  std::vector<FramePrediction> predictions(frames.size());
  int first_predicted = -1;
  std::vector<int> degenerate;
  // Frames in batches of options.batch: read and crop each, PoseNet (and DefNet) on the batch's
  // crops in one forward pass, then each frame's alignment, skinning and checks.
  const int batch = std::max(1, options.batch);
  for (size_t begin = 0; begin < frames.size(); begin += batch) {
    const size_t end = std::min(frames.size(), begin + batch);
    std::vector<std::vector<std::string>> warnings(end - begin);
    std::vector<std::vector<Eigen::Vector3d>> detections(end - begin);
    std::vector<bool> predicted(end - begin, false);
    std::vector<MonocularPose*> cropped;
    for (size_t f = begin; f < end; ++f) {
      const int frame = frames[f];
      MonocularPose& pose = predictions[f].pose;
      std::vector<std::string>& warned = warnings[f - begin];
      const auto start = std::chrono::steady_clock::now();
      detections[f - begin] = sequence.ReadLandmarkDetections(
          camera, frame, character.landmarks, -1, MissingKeypoints::kNoDetection, &degenerate);
      for (int m : degenerate)
        warned.push_back("invalid_keypoint:" + cam.name + "/landmark " + std::to_string(m));
      const bool masked =
          options.use_masks && std::filesystem::exists(sequence.MaskPath(camera, frame));
      const cv::Mat image = sequence.ReadImage(camera, frame);
      cv::Mat mask = masked ? sequence.ReadMask(camera, frame) : cv::Mat();
      if (masked && cv::countNonZero(mask) == 0) {
        // The segmentation lost the person (or the person left the view): a mask would black
        // out the whole crop, so the crop keeps its background.
        warned.push_back("empty_mask:" + cam.name);
        mask = cv::Mat();
      }
      predictions[f].report["read_ms"] = MillisecondsSince(start);
      int usable = 0;
      for (const Eigen::Vector3d& d : detections[f - begin])
        usable += d.allFinite() && d[2] >= kMinKeypointConfidence;
      // One ray leaves the depth to the alignment's regularisation: t is a guess along it.
      if (usable == 1) warned.push_back("one_detection:" + cam.name);
      predicted[f - begin] = predictor.Crop(image, mask, detections[f - begin], &pose);
      if (predicted[f - begin]) cropped.push_back(&pose);
    }
    predictor.Regress(cropped);
    std::vector<MonocularPose*> placed;
    std::vector<size_t> placed_frames;
    for (size_t f = begin; f < end; ++f) {
      MonocularPose& pose = predictions[f].pose;
      std::vector<std::string>& warned = warnings[f - begin];
      if (!predicted[f - begin]) {
        warned.push_back("no_detections");
        continue;
      }
      predictor.Place(cam, detections[f - begin], &pose);
      if (!IsFinite(pose)) {
        predicted[f - begin] = false;
        warned.push_back("non_finite_prediction");
        continue;
      }
      // The one camera's alignment fits lines, not rays: a landmark can land behind the camera.
      for (int m = 0; m < character.landmarks.Size(); ++m)
        if (cam.Depth(pose.landmarks_in_world[m]) <= 0)
          warned.push_back("behind_camera:" + cam.name + "/landmark " + std::to_string(m));
      placed.push_back(&pose);
      placed_frames.push_back(f);
    }
    double defnet_ms = 0;
    if (defnet && !placed.empty()) {
      std::vector<std::vector<double>> eulers, translations;
      defnet_ms = defnet->DeformAll(cam, placed, &eulers, &translations);
      for (size_t p = 0; p < placed.size(); ++p) {
        const size_t f = placed_frames[p];
        NodeDeformation& d = predictions[f].deformation;
        d.euler = Eigen::Map<const Eigen::VectorXd>(eulers[p].data(), eulers[p].size());
        d.translation =
            Eigen::Map<const Eigen::VectorXd>(translations[p].data(), translations[p].size());
        if (!IsFinite(*placed[p]) || !d.euler.allFinite() || !d.translation.allFinite()) {
          predicted[f - begin] = false;
          warnings[f - begin].push_back("non_finite_deformation");
        }
      }
    }
    for (size_t f = begin; f < end; ++f) {
      FramePrediction& prediction = predictions[f];
      MonocularPose& pose = prediction.pose;
      pose.crop.release();  // only DefNet reads it
      nlohmann::json& report = prediction.report;
      if (predicted[f - begin]) {
        prediction.predicted = true;
        if (first_predicted < 0) first_predicted = static_cast<int>(f);
        report["status"] = "predicted";
        report["crop_ms"] = pose.crop_ms;
        report["network_ms"] = pose.network_ms;
        report["alignment_skinning_ms"] = pose.alignment_skinning_ms;
        if (defnet) report["defnet_ms"] = defnet_ms;
      }
      report["warnings"] = warnings[f - begin];
      if ((f + 1) % 20 == 0 || f + 1 == frames.size())
        progress << "infer: " << f + 1 << "/" << frames.size() << " frames\n";
    }
  }
  if (first_predicted < 0)
    throw Error("infer: no frame of " + options.dataset + " has a usable detection in camera " +
                cam.name + " (" + std::to_string(frames.size()) + " frames read)");

  // A frame without a prediction of its own holds the last one before it (before the first, the
  // first): the outputs have every frame, finite, as eval's protocol needs; its report says so.
  FramePoints landmarks_out;
  MeshSequence meshes;
  Motion motion;
  motion.fps = sequence.info().fps;
  nlohmann::json per_frame = nlohmann::json::object(), skipped = nlohmann::json::array();
  int source = first_predicted;
  for (size_t f = 0; f < frames.size(); ++f) {
    const int frame = frames[f];
    if (predictions[f].predicted) source = static_cast<int>(f);
    const FramePrediction& used = predictions[source];
    const MonocularPose& pose = used.pose;
    nlohmann::json report = predictions[f].report;
    if (!predictions[f].predicted) {
      report["status"] = "held";
      report["held_from"] = frames[source];
      skipped.push_back(frame);
    }
    if (defnet) deformation.frames[frame] = used.deformation;
    NamedPoints& named = landmarks_out[frame];
    for (int m = 0; m < character.landmarks.Size(); ++m)
      named.emplace_back(character.landmarks.landmarks[m].name, pose.landmarks_in_world[m]);
    meshes.frame_ids.push_back(frame);
    meshes.frames.push_back(pose.vertices_in_world);
    motion.frame_ids.push_back(frame);
    motion.frames.push_back(pose.dofs);
    const Eigen::Vector3d& t = pose.translation;
    report["translation"] = {t.x(), t.y(), t.z()};
    per_frame[std::to_string(frame)] = report;
  }
  nlohmann::json smoothing = nullptr;
  if (options.smooth) {
    TemporalFilterOptions filter = options.smoothing;
    filter.fps = sequence.info().fps;
    SmoothPrediction(filter, &landmarks_out, &meshes);
    smoothing = SmoothingToJson(filter);
  }
  std::filesystem::create_directories(options.out);
  const Eigen::Matrix3d& r = world_from_model.rotation;
  WriteFramePoints(options.out + "/landmarks3d.json", landmarks_out);
  WriteSkeletoolMeshes(options.out + "/meshes.meshes", meshes);
  WriteSkeletoolMotion(options.out + "/motion.motion", motion);
  if (defnet) WriteDeformation(options.out + "/deformation.json", deformation);
  WriteJsonFile(
      options.out + "/report.json",
      {{"format", "deepcap infer v1"},
       {"run", options.run},
       {"checkpoint_iteration", predictor.checkpoint_iteration()},
       {"defnet", options.defnet.empty() ? nlohmann::json() : nlohmann::json(options.defnet)},
       {"dataset", options.dataset},
       {"input_camera", cam.name},
       {"world_from_model_rotation",
        {{r(0, 0), r(0, 1), r(0, 2)}, {r(1, 0), r(1, 1), r(1, 2)}, {r(2, 0), r(2, 1), r(2, 2)}}},
       {"smoothing", smoothing},
       {"frames", per_frame},
       {"skipped_frames", skipped}});
}

}  // namespace deepcap
