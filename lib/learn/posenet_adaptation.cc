#include "learn/posenet_adaptation.h"

#include <filesystem>

#include "core/error.h"
#include "io/json_util.h"
#include "io/sequence.h"
#include "learn/defnet_training.h"
#include "learn/posenet_training.h"

namespace deepcap {

namespace {

bool AdaptDefNet(const PoseNetAdaptationOptions& options, const std::string& input_camera,
                 std::ostream& progress) {
  const std::string run_path = options.defnet + "/run.json";
  const nlohmann::json run = ReadJsonFile(run_path);
  if (run.value("net", "") != "defnet") throw Error(run_path + ": expected a defnet run");
  const nlohmann::json& o = run.at("options");
  DefNetTrainingOptions train;
  train.posenet = options.out;  // the adapted PoseNet
  train.dataset = options.dataset;
  train.out = options.out + "/defnet";
  train.cameras = input_camera;
  train.frames = options.frames;
  train.graph = options.defnet + "/graph.json";
  train.iterations = options.iterations;
  train.batch = options.batch;
  train.lr = options.lr;
  train.augment = o.at("augment");
  train.crop_scale_jitter = o.at("crop_jitter").at(0);
  train.crop_shift_jitter = o.at("crop_jitter").at(1);
  train.use_masks = options.use_masks;
  train.silhouette_scale = o.at("silhouette_scale");
  train.silhouette_weight = o.at("weights").at(0);
  train.keypoint_graph_weight = o.at("weights").at(1);
  train.arap_weight = o.at("weights").at(2);
  train.pose_input = o.value("pose_input", false);
  train.node_head = o.value("node_head", false);
  train.placement = o.value("placement", "detections");  // runs made before the option
  train.node_head_lr_scale = o.value("node_head_lr_scale", train.node_head_lr_scale);
  train.pose_perturbation = o.value("pose_perturbation", 0.0);
  train.init_from_posenet = false;
  train.init_run = options.defnet;
  train.seed = options.seed;
  train.threads = options.threads;
  train.checkpoint_every = options.checkpoint_every;
  train.device = options.device;
  train.stop_after = options.stop_after;
  progress << "adapt: DefNet from " << options.defnet << " into " << train.out << "\n";
  return TrainDefNet(train, progress);
}

}  // namespace

bool AdaptPoseNet(const PoseNetAdaptationOptions& options, std::ostream& progress) {
  if (options.run.empty()) throw Error("adapt: expected --run (a trained PoseNet run)");
  if (options.dataset.empty()) throw Error("adapt: expected --dataset (the test footage)");
  const std::string run_path = options.run + "/run.json";
  const nlohmann::json run = ReadJsonFile(run_path);
  if (run.value("net", "") != "posenet") throw Error(run_path + ": expected a posenet run");
  const nlohmann::json& o = run.at("options");
  // A network is person-specific: the footage must show the character the run was trained for.
  const Sequence footage = Sequence::Open(options.dataset);
  namespace fs = std::filesystem;
  if (fs::weakly_canonical(run.value("character", "")) !=
      fs::weakly_canonical(footage.CharacterPath()))
    throw Error(options.dataset + ": its character " + footage.CharacterPath() +
                " is not the one " + run_path + " was trained for (" + run.value("character", "") +
                ")");
  PoseNetTrainingOptions train;
  train.dataset = options.dataset;
  train.out = options.out;
  train.cameras = options.input_camera.empty() ? footage.info().cameras[0] : options.input_camera;
  train.frames = options.frames;
  train.backbone = o.at("backbone");
  train.width = o.at("width");
  train.input = o.at("input");
  train.crop_margin = o.at("crop_margin");
  train.augment = o.at("augment");
  if (o.contains("crop_jitter")) {
    train.crop_scale_jitter = o.at("crop_jitter").at(0);
    train.crop_shift_jitter = o.at("crop_jitter").at(1);
  }
  train.iterations = options.iterations;
  train.batch = options.batch;
  train.lr = options.lr;
  train.lr_schedule = "cosine";
  train.landmark_schedule = "0,0,0";
  train.mean_pose_frames = 0;  // the head comes with the weights
  train.init_run = options.run;
  train.seed = options.seed;
  train.threads = options.threads;
  train.checkpoint_every = options.checkpoint_every;
  train.device = options.device;
  train.stop_after = options.stop_after;
  train.use_masks = options.use_masks;
  if (!TrainPoseNet(train, progress)) return false;
  if (options.defnet.empty()) return true;
  return AdaptDefNet(options, train.cameras, progress);
}

}  // namespace deepcap
