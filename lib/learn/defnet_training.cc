#include "learn/defnet_training.h"

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <optional>
#include <random>
#include <thread>

#include "core/error.h"
#include "core/frame_selection.h"
#include "core/heap_reuse.h"
#include "core/stopwatch.h"
#include "core/string_list.h"
#include "io/character_io.h"
#include "io/graph_io.h"
#include "io/json_util.h"
#include "io/sequence.h"
#include "layers/posed_surface.h"
#include "learn/crop.h"
#include "learn/crop_cache.h"
#include "learn/crop_poses.h"
#include "learn/data_parallel.h"
#include "learn/defnet.h"
#include "learn/energy_bridge.h"
#include "learn/learning_rate.h"
#include "learn/node_input.h"
#include "learn/pose_input.h"
#include "learn/posenet.h"
#include "learn/posenet_input.h"
#include "learn/silhouette_cache.h"
#include "learn/training_checkpoint.h"
#include "learn/training_setup.h"
#include "model/triangulation.h"
#include "solve/frame_observations_io.h"

namespace deepcap {
namespace {

using Clock = std::chrono::steady_clock;

// Detections of the pelvis at or below this confidence are left out of its triangulation.
constexpr double kPelvisMinConfidence = 0.1;

// Options added later are recorded only when they differ from their defaults, so runs made
// before them still resume.
nlohmann::json OptionsToJson(const DefNetTrainingOptions& o, int world_size) {
  nlohmann::json j = {{"posenet", o.posenet},
                      {"dataset", o.dataset},
                      {"cameras", o.cameras},
                      {"frames", o.frames},
                      {"graph", o.graph},
                      {"graph_nodes", o.graph_nodes},
                      {"iterations", o.iterations},
                      {"batch", o.batch},
                      {"lr", o.lr},
                      {"lr_schedule", o.lr_schedule},
                      {"augment", o.augment},
                      {"use_masks", o.use_masks},
                      {"crop_jitter", {o.crop_scale_jitter, o.crop_shift_jitter}},
                      {"silhouette_scale", o.silhouette_scale},
                      {"silhouette_cameras", o.silhouette_cameras},
                      {"weights", {o.silhouette_weight, o.keypoint_graph_weight, o.arap_weight}},
                      {"init_from_posenet", o.init_from_posenet},
                      {"init_run", o.init_run},
                      {"seed", o.seed},
                      {"checkpoint_every", o.checkpoint_every}};
  if (o.posenet_on_augmented_crops) j["posenet_on_augmented_crops"] = true;
  if (!o.pose_folds.empty()) j["pose_folds"] = o.pose_folds;
  if (o.pose_input) j["pose_input"] = true;
  if (o.node_head) j["node_head"] = true;
  if (o.placement != "detections") j["placement"] = o.placement;
  if (o.node_head) j["node_head_lr_scale"] = o.node_head_lr_scale;
  if (o.pose_perturbation > 0) j["pose_perturbation"] = o.pose_perturbation;
  if (world_size > 1) j["world_size"] = world_size;
  return j;
}

void CheckOptions(const DefNetTrainingOptions& o) {
  if (o.posenet.empty()) throw Error("--posenet: expected a trained PoseNet run");
  if (o.dataset.empty()) throw Error("--dataset: expected a sequence folder");
  if (o.out.empty()) throw Error("--out: expected a run folder");
  if (o.iterations < 1 || o.batch < 1 || !(o.lr > 0))
    throw Error("train: expected iterations, batch >= 1 and lr > 0");
  if (!(o.silhouette_scale > 0 && o.silhouette_scale <= 1))
    throw Error("--silhouette_scale: expected a value in (0, 1]");
  if (o.silhouette_cameras < 0) throw Error("--silhouette_cameras: expected 0 (all) or a count");
  if (!(o.crop_scale_jitter >= 0 && o.crop_scale_jitter < 1 && o.crop_shift_jitter >= 0 &&
        o.crop_shift_jitter < 1))
    throw Error("--crop_jitter: expected a zoom and a shift range in [0, 1)");
  if (!(o.silhouette_weight >= 0 && o.keypoint_graph_weight >= 0 && o.arap_weight >= 0))
    throw Error("train: expected non-negative loss weights");
  CheckLearningRateSchedule(o.lr_schedule);
  if (o.placement != "detections" && o.placement != "pelvis")
    throw Error("--placement: expected detections or pelvis, found '" + o.placement + "'");
  if (!(o.node_head_lr_scale > 0)) throw Error("--node_head_lr_scale: expected a value > 0");
  if (!(o.pose_perturbation >= 0)) throw Error("--pose_perturbation: expected a value >= 0");
  if ((o.pose_input || o.pose_perturbation > 0 || o.node_head) && o.posenet_on_augmented_crops)
    throw Error(
        "--posenet_on_augmented_crops: not with --pose_input, --pose_perturbation or --node_head");
  if (!o.pose_folds.empty() && o.posenet_on_augmented_crops)
    throw Error("--pose_folds: not with --posenet_on_augmented_crops (which poses by --posenet)");
}

// The frame numbers of `sequence` a fold (a PoseNet run) trained on, checked to share `posenet`'s
// dataset and crops.
std::vector<int> FoldTrainingFrames(const std::string& fold, const PoseNetRun& posenet,
                                    const std::string& dataset, const Sequence& sequence) {
  namespace fs = std::filesystem;
  const nlohmann::json record = ReadJsonFile(fold + "/run.json");
  const std::string what = "--pose_folds: " + fold;
  if (record.value("net", "") != "posenet") throw Error(what + ": expected a PoseNet run");
  const nlohmann::json options = record.value("options", nlohmann::json::object());
  const std::string trained_on = options.value("dataset", "");
  if (fs::weakly_canonical(trained_on) != fs::weakly_canonical(dataset))
    throw Error(what + ": expected a run trained on " + dataset + ", found one on " + trained_on);
  if (options.value("input", -1) != posenet.input ||
      options.value("crop_margin", -1.0) != posenet.crop_margin)
    throw Error(what + ": expected --posenet's crop size and margin");
  return SelectFrameNumbers(options.value("frames", ""), sequence.info().frames, what + " frames");
}

// Links the PoseNet run's crop cache into the DefNet run when it has none: BuildCropCache then
// loads it when it holds this run's crops, and otherwise replaces the links by renaming (the
// PoseNet run's files are never written).
void LinkCropCache(const std::string& posenet_run, const std::string& out) {
  namespace fs = std::filesystem;
  for (const char* name : {"crops.bin", "crops.json"}) {
    const fs::path from = fs::path(posenet_run) / name, to = fs::path(out) / name;
    if (fs::exists(to) || !fs::exists(from)) continue;
    std::error_code error;
    fs::create_hard_link(from, to, error);
    if (error) return;  // another file system: the cache is built here
  }
}

}  // namespace

bool TrainDefNet(const DefNetTrainingOptions& options, std::ostream& progress) {
  CheckOptions(options);
  const int threads = StartTrainingThreads(options.threads);
  const torch::Device device(options.device);
  const Distributed one_process;
  const Distributed& group = options.distributed ? *options.distributed : one_process;
  const int ranks = group.size();
  // Rank 0 alone prepares the run folder and reports; the others wait for it, then read it.
  std::ostream discard(nullptr);
  std::ostream& report = group.main() ? progress : discard;

  const Sequence sequence = Sequence::Open(options.dataset, SplitList(options.cameras));
  const Character character = LoadSequenceCharacter(sequence);
  const nlohmann::json posenet_record = ReadJsonFile(options.posenet + "/run.json");
  PoseNetRun posenet = OpenPoseNetRun(options.posenet, character.skeleton);
  const nlohmann::json& posenet_options = posenet_record.at("options");
  if (posenet.checkpoint_iteration >= 0)
    report << "train: " << options.posenet << " has no posenet.pt yet; its checkpoint at "
           << "iteration " << posenet.checkpoint_iteration << " poses DefNet's samples\n";
  const std::vector<int> frames = SelectSequenceFrames(sequence, options.frames);
  std::vector<std::string> pose_runs = {options.posenet};
  std::vector<int> fold_of_frame;  // index into pose_runs, per frame (folds only)
  if (!options.pose_folds.empty()) {
    pose_runs = SplitList(options.pose_folds);
    std::vector<std::vector<int>> trained;
    for (const std::string& fold : pose_runs)
      trained.push_back(FoldTrainingFrames(fold, posenet, options.dataset, sequence));
    fold_of_frame = HeldOutFoldOfFrames(frames, trained, "--pose_folds");
  }

  if (!group.main()) WaitForRunFolder(group, options.out);
  std::filesystem::create_directories(options.out);
  const std::string run_path = options.out + "/run.json", graph_path = options.out + "/graph.json";
  const std::string checkpoint = options.out + "/checkpoint.pt";
  nlohmann::json run = {{"format", "deepcap run v1"},
                        {"net", "defnet"},
                        {"character", sequence.CharacterPath()},
                        {"landmarks", sequence.LandmarksPath()},
                        {"backbone", posenet_options.at("backbone")},
                        {"width", posenet_options.at("width")},
                        {"input", posenet.input},
                        {"crop_margin", posenet.crop_margin},
                        {"translation_unit_mm", kDefNetTranslationUnitMm},
                        {"options", OptionsToJson(options, ranks)}};
  const bool fresh = CheckRunRecord(options.out, run["options"]);
  // A finished run (its model and a log of every iteration) has nothing left to do: return
  // before the minutes of preparing its data.
  if (!fresh && std::filesystem::exists(options.out + "/defnet.pt") &&
      ReadLogRows(options.out + "/log.csv", options.iterations).size() ==
          static_cast<size_t>(options.iterations)) {
    report << "train: " << options.out << " is complete (" << options.iterations
           << " iterations)\n";
    if (group.main()) group.Barrier();  // the others find it complete too
    return true;
  }
  // The graph: the run's own copy once written, so outputs and graph always belong together.
  EmbeddedGraph graph;
  if (std::filesystem::exists(graph_path)) {
    graph = ReadEmbeddedGraphFor(graph_path, character);
  } else if (!options.graph.empty()) {
    graph = ReadEmbeddedGraphFor(options.graph, character);
  } else {
    graph = BuildEmbeddedGraphFromTemplate(character.mesh, options.graph_nodes,
                                           character.vertex_rigidity, 0,
                                           LandmarkRestPositions(character));
  }
  if (!std::filesystem::exists(graph_path) && group.main()) WriteEmbeddedGraph(graph_path, graph);
  const int nodes = graph.NumNodes();
  run["num_nodes"] = nodes;
  const int pose_channels = options.pose_input ? kPoseInputChannels : 0;
  if (pose_channels > 0) run["pose_channels"] = pose_channels;
  if (options.node_head) run["head"] = "nodes";

  // Data: detections, crops (PoseNet's when it has them), PoseNet's poses, small masks.
  std::vector<FrameObservations> observations;
  for (int frame : frames)
    observations.push_back(ReadFrameObservations(sequence, frame, character.landmarks));
  if (group.main()) LinkCropCache(options.posenet, options.out);
  const CropCache cache =
      BuildCropCache(sequence, frames, observations, posenet.input, posenet.crop_margin,
                     options.out, report, options.use_masks);
  if (cache.valid.empty()) throw Error(options.dataset + ": no training crop has detections");
  std::vector<int> run_of_item;
  if (!options.pose_folds.empty()) {
    std::vector<int> crops(pose_runs.size(), 0);
    for (const CropItem& item : cache.items) run_of_item.push_back(fold_of_frame[item.frame_index]);
    for (int i : cache.valid) ++crops[run_of_item[i]];
    report << "train: cross-fitted poses:";
    for (size_t k = 0; k < pose_runs.size(); ++k)
      report << " " << pose_runs[k] << " poses " << crops[k] << " crops"
             << (k + 1 < crops.size() ? "," : "\n");
  }
  std::vector<CropPose> poses =
      PoseNetCropPoses(pose_runs, run_of_item, character, sequence.rig(), cache, observations,
                       options.device, options.out + "/posenet_poses.bin", report);
  // Pelvis placement: per frame, the pelvis the training cameras' detections triangulate to.
  const int pelvis = character.landmarks.Find("pelvis");
  std::vector<std::optional<Eigen::Vector3d>> pelvis_of_frame(frames.size());
  if (options.placement == "pelvis" && pelvis < 0)
    report << "train: " << sequence.LandmarksPath()
           << " has no 'pelvis': the poses keep t aligned to the detections\n";
  if (options.placement == "pelvis" && pelvis >= 0) {
    int triangulated = 0;
    for (size_t f = 0; f < frames.size(); ++f) {
      std::vector<Eigen::Vector3d> detections;
      for (const std::vector<Eigen::Vector3d>& camera : observations[f].keypoints)
        detections.push_back(camera[pelvis]);
      Eigen::Vector3d p;
      if (TriangulateDetections(sequence.rig(), detections, kPelvisMinConfidence, &p))
        pelvis_of_frame[f] = p, ++triangulated;
    }
    report << "train: the pelvis triangulates in " << triangulated << "/" << frames.size()
           << " frames (the others keep t aligned to the detections)\n";
  }
  // t for a crop's pose: aligned to the detections, then, by pelvis placement, moved so that the
  // posed pelvis lands on the triangulated one.
  auto place = [&](const CropItem& item, const Eigen::VectorXd& dofs,
                   const RigidTransformd& world_from_model,
                   std::vector<Eigen::Vector3d>* landmarks) {
    std::vector<Eigen::Vector3d> own;
    std::vector<Eigen::Vector3d>* at = landmarks ? landmarks : &own;
    Eigen::Vector3d t = AlignedTranslation(character, dofs, world_from_model, sequence.rig(),
                                           observations[item.frame_index].keypoints, at);
    const std::optional<Eigen::Vector3d>& target = pelvis_of_frame[item.frame_index];
    if (options.placement == "pelvis" && target) {
      const Eigen::Vector3d shift = *target - (*at)[pelvis];
      t += shift;
      for (Eigen::Vector3d& x : *at) x += shift;
    }
    return t;
  };
  if (options.placement == "pelvis" && pelvis >= 0) {
    double moved = 0;
    for (int i : cache.valid) {
      const CropItem& item = cache.items[i];
      const Eigen::Vector3d t = place(
          item, poses[i].dofs, ModelFrameOfCamera(sequence.rig().cameras[item.camera]), nullptr);
      moved += (t - poses[i].translation).norm();
      poses[i].translation = t;
    }
    report << "train: the pelvis placement moves PoseNet's poses by " << moved / cache.valid.size()
           << " mm on average\n";
  }
  const SilhouetteCache silhouettes(sequence, frames, options.silhouette_scale, report);
  const Rig& rig = silhouettes.rig();
  const double s = options.silhouette_scale;
  std::vector<FrameObservations> scaled(observations.size());
  for (size_t f = 0; f < observations.size(); ++f) {
    scaled[f].frame = observations[f].frame;
    for (const std::vector<Eigen::Vector3d>& camera : observations[f].keypoints) {
      std::vector<Eigen::Vector3d> k;
      for (const Eigen::Vector3d& d : camera) k.push_back(DetectionAtScale(d, s));
      scaled[f].keypoints.push_back(std::move(k));
    }
  }

  torch::manual_seed(options.seed);
  DefNet net(ParseResNetDepth(posenet_options.at("backbone")), posenet_options.at("width"), nodes,
             pose_channels, options.node_head);
  if (fresh && group.main() && options.init_from_posenet && options.init_run.empty()) {
    net->InitialiseBackboneFrom(posenet.net->backbone());
    progress << "train: DefNet's backbone starts from " << options.posenet << "\n";
  }
  if (fresh && group.main() && !options.init_run.empty()) {
    try {
      LoadRunWeights(options.init_run, "defnet.pt", *net);
    } catch (const c10::Error& e) {
      throw Error(options.init_run + ": its DefNet does not fit this run's (backbone, width, " +
                  "graph): " + e.what_without_backtrace());
    }
    progress << "train: starting from the weights of " << options.init_run << "\n";
  }
  if (fresh && group.main()) WriteJsonFile(run_path, run);
  if (group.main()) group.Barrier();  // the folder is ready: the others read it now
  if (options.posenet_on_augmented_crops) {
    posenet.net->to(device);
  } else {
    posenet.net = nullptr;  // PoseNet's work is done (its poses are computed)
  }
  std::vector<CropPose> augmented_poses(options.batch);

  net->to(device);
  // A node head learns in a group of its own, at node_head_lr_scale times the rate.
  std::vector<torch::optim::OptimizerParamGroup> groups = {
      torch::optim::OptimizerParamGroup(net->OtherParameters())};
  if (net->node_head()) groups.emplace_back(net->NodeHeadParameters());
  const std::vector<double> group_scale = {1.0, options.node_head_lr_scale};
  torch::optim::Adam optimiser(groups, torch::optim::AdamOptions(options.lr));
  LossWeights weights;
  // With a camera subset, each sample's silhouette term is scaled so that its expectation over
  // the subsets is the term over every camera.
  const int subset = options.silhouette_cameras > 0 && options.silhouette_cameras < rig.Size()
                         ? options.silhouette_cameras
                         : rig.Size();
  weights.silhouette = options.silhouette_weight / (s * s) * rig.Size() / subset;
  weights.keypoint_graph = options.keypoint_graph_weight / (s * s);
  weights.arap = options.arap_weight;
  LossLayout layout;  // MVBL's deformation stage
  layout.silhouette_rows = 4;
  FrameObservations first = scaled[0];
  for (int c = 0; c < rig.Size(); ++c) first.distance_fields.emplace_back(silhouettes.Mask(0, c));
  EnergyPool pool(
      [&] {
        return std::make_unique<FrameEnergy>(character, &graph, rig, first, weights,
                                             kDeformationTerms, layout);
      },
      threads);
  BridgeLayout bridge;
  bridge.groups = kDeformationGroups;
  bridge.indices.resize(6 * nodes);
  std::iota(bridge.indices.begin(), bridge.indices.end(), 0);
  bridge.skip_failed_samples = true;
  std::mt19937_64 rng(options.seed);

  int start = 0;
  if (!fresh) {
    start = LoadTrainingCheckpoint(checkpoint, *net, optimiser, &rng);
    report << "train: resuming " << options.out << " at iteration " << start << "\n";
  }
  if (ranks > 1) StartDataParallel(group, options.out, start, *net, net->backbone(), report);
  const std::string log_path = options.out + "/log.csv";
  std::vector<std::string> log_rows = ReadLogRows(log_path, start);
  // The log first (see PoseNet's training): a kill between the two loses no rows.
  auto save = [&](int iteration) {
    if (!group.main()) return;
    WriteLogAndPlot(log_path,
                    std::string("iteration,loss_total,silhouette,keypoint_graph,arap,lr,seconds,"
                                "data_s,network_s,bridge_s") +
                        (ranks > 1 ? ",allreduce_s" : ""),
                    log_rows, options.out + "/loss.png", /*timing_columns=*/ranks > 1 ? 5 : 4);
    SaveTrainingCheckpoint(checkpoint, *net, optimiser, iteration, rng);
  };

  net->train();
  std::uniform_int_distribution<size_t> pick(0, cache.valid.size() - 1);
  const auto began = Clock::now();
  int done = 0;
  const int batch = options.batch;
  std::vector<EnergySample> samples(batch);
  std::vector<FrameObservations> batch_observations(batch);
  std::vector<int> items(batch);
  std::vector<std::vector<int>> sample_cameras(batch);
  std::vector<int> all_cameras(rig.Size());
  std::iota(all_cameras.begin(), all_cameras.end(), 0);
  std::vector<cv::Mat> crops(batch);
  std::vector<cv::Matx23d> jitters(batch);
  // Pose conditioning and perturbation: each sample's pose, DOF noise and renderer.
  const bool own_poses = options.pose_input || options.pose_perturbation > 0 || options.node_head;
  const bool posed_template = options.pose_input || options.node_head;
  std::vector<float> node_inputs(options.node_head ? batch * nodes * kNodeInputValues : 0);
  std::vector<CropPose> sample_poses(batch);
  std::vector<std::vector<double>> noise(batch);
  std::vector<std::unique_ptr<PoseInputRenderer>> renderers;
  if (options.pose_input)
    for (int b = 0; b < batch; ++b)
      renderers.push_back(std::make_unique<PoseInputRenderer>(character));
  std::vector<double> perturbation_mm(batch, 0.0);
  for (int iteration = start; iteration < options.iterations; ++iteration) {
    if (options.stop_after >= 0 && done == options.stop_after) return false;
    const auto step_start = Clock::now();
    const double collective_start = group.CollectiveSeconds();
    std::vector<torch::Tensor> images;
    images.reserve(batch);
    for (int combined = 0; combined < ranks * batch; ++combined) {
      // Every process draws the whole combined batch, as one process would; each keeps its slice.
      const int item = cache.valid[pick(rng)];
      const uint32_t sample_seed = static_cast<uint32_t>(rng());
      if (combined / batch != group.rank()) continue;
      const int b = combined % batch;
      items[b] = item;
      std::mt19937 sample_rng(sample_seed);
      crops[b] = AugmentCrop(cache.Crop(items[b]), options.augment,
                             {options.crop_scale_jitter, options.crop_shift_jitter}, &sample_rng,
                             &jitters[b]);
      sample_cameras[b] = all_cameras;
      if (subset < rig.Size()) {
        std::shuffle(sample_cameras[b].begin(), sample_cameras[b].end(), sample_rng);
        sample_cameras[b].resize(subset);
      }
      noise[b].assign(options.pose_perturbation > 0 ? posenet.regressed.size() : 0, 0.0);
      std::normal_distribution<double> gaussian(0.0, options.pose_perturbation);
      for (double& n : noise[b]) n = gaussian(sample_rng);
    }
    // Each sample's observations: its frame's detections and the distance fields of its cameras.
    at::parallel_for(0, batch, 1, [&](int64_t from, int64_t to) {
      for (int64_t b = from; b < to; ++b) {
        const CropItem& item = cache.items[items[b]];
        FrameObservations& o = batch_observations[b];
        o.keypoints = scaled[item.frame_index].keypoints;
        o.frame = item.frame;
        o.input_camera = item.camera;
        o.world_from_model = ModelFrameOfCamera(sequence.rig().cameras[item.camera]);
        o.distance_fields.assign(rig.Size(), DistanceField());
        for (int c : sample_cameras[b])
          o.distance_fields[c] = DistanceField(silhouettes.Mask(item.frame_index, c));
      }
    });
    if (own_poses) {
      at::parallel_for(0, batch, 1, [&](int64_t from, int64_t to) {
        for (int64_t b = from; b < to; ++b) {
          const CropItem& item = cache.items[items[b]];
          CropPose& pose = sample_poses[b];
          pose = poses[items[b]];
          if (!noise[b].empty()) {
            pose.dofs = PerturbedDofs(character.skeleton, pose.dofs, posenet.regressed, noise[b]);
            std::vector<Eigen::Vector3d> before, after;  // the landmarks, first batch only
            if (done == 0)
              place(item, poses[items[b]].dofs, batch_observations[b].world_from_model, &before);
            pose.translation = place(item, pose.dofs, batch_observations[b].world_from_model,
                                     done == 0 ? &after : nullptr);
            double sum = 0;
            for (size_t m = 0; m < after.size(); ++m) sum += (after[m] - before[m]).norm();
            perturbation_mm[b] = after.empty() ? 0 : sum / after.size();
          }

          if (posed_template) {
            std::vector<Eigen::Vector3d> vertices =
                PosedSurface(character, nullptr, pose.dofs, Eigen::Vector3d::Zero(), {}, {});
            for (Eigen::Vector3d& x : vertices)
              x = batch_observations[b].world_from_model * x + pose.translation;
            const Camera& camera = sequence.rig().cameras[item.camera];
            const cv::Matx23d crop_from_image =
                ComposeAffine(jitters[b], CropFromImage(item.box, cache.size));
            if (options.pose_input)
              renderers[b]->Render(camera, crop_from_image, cache.size, vertices);
            if (options.node_head)
              ComputeNodeInputs(graph, vertices, camera, crop_from_image, cache.size,
                                node_inputs.data() + b * nodes * kNodeInputValues);
          }
        }
      });
      if (done == 0 && options.pose_perturbation > 0)
        report << "train: the pose perturbation moves the landmarks by "
               << std::accumulate(perturbation_mm.begin(), perturbation_mm.end(), 0.0) / batch
               << " mm on average (first batch)\n";
    }
    for (int b = 0; b < batch; ++b) {
      images.push_back(options.pose_input ? CropAndPoseToInput(crops[b], renderers[b]->channels())
                                          : CropToInput(crops[b]));
      const CropPose& pose = own_poses ? sample_poses[b] : poses[items[b]];
      samples[b] = EnergySample();
      samples[b].observations = &batch_observations[b];
      samples[b].dofs = pose.dofs.data();
      samples[b].translation = pose.translation.data();
    }
    if (options.posenet_on_augmented_crops) {
      // The frozen PoseNet on the very input DefNet sees, as at test time.
      torch::NoGradGuard no_grad;
      const torch::Tensor out = posenet.net->forward(torch::stack(images).to(device))
                                    .to(torch::kCPU, torch::kDouble)
                                    .contiguous();
      const double* o = out.data_ptr<double>();
      for (int b = 0; b < batch; ++b) {
        const CropItem& item = cache.items[items[b]];
        CropPose& pose = augmented_poses[b];
        pose.dofs = character.rest_dofs;
        for (size_t j = 0; j < posenet.regressed.size(); ++j)
          pose.dofs[posenet.regressed[j]] = o[b * posenet.regressed.size() + j];
        pose.translation = place(item, pose.dofs, batch_observations[b].world_from_model, nullptr);
        samples[b].dofs = pose.dofs.data();
        samples[b].translation = pose.translation.data();
      }
    }
    const double data_seconds = SecondsSince(step_start);
    const double lr = LearningRate(options.lr_schedule, options.lr, iteration, options.iterations);
    SetAdamLearningRate(optimiser, lr, group_scale);
    optimiser.zero_grad();
    auto mark = Clock::now();
    const torch::Tensor outputs = net->forward(
        torch::stack(images).to(device),
        options.node_head ? torch::from_blob(node_inputs.data(), {batch, nodes, kNodeInputValues})
                                .clone()
                                .to(device)
                          : torch::Tensor());
    double network_seconds = SecondsSince(mark);
    mark = Clock::now();
    BridgeResult result;
    const torch::Tensor loss = EnergyLoss(outputs, samples, bridge, &pool, &result);
    const double bridge_seconds = SecondsSince(mark);
    const int failed = ReportFailedSamples(result.evaluation.errors, iteration, report);
    mark = Clock::now();
    // The combined batch's loss and terms: sums over the processes' evaluated samples.
    StepTotals totals = {static_cast<double>(batch - failed), result.evaluation.costs.sum(),
                         result.evaluation.term_costs.colwise().sum()};
    DataParallelBackward(group, &totals, loss, *net);
    optimiser.step();
    network_seconds += SecondsSince(mark);
    const double seconds = SecondsSince(step_start);
    const double collective_seconds = group.CollectiveSeconds() - collective_start;
    network_seconds -= collective_seconds;  // the batch norms' collectives among them
    const double loss_value = ranks > 1 ? totals.Loss() : loss.item<double>();
    const Eigen::VectorXd per_term = totals.terms / std::max(1.0, totals.evaluated);
    char row[320];
    std::snprintf(row, sizeof(row), "%d,%.9g,%.9g,%.9g,%.9g,%g,%.4f,%.4f,%.4f,%.4f", iteration,
                  loss_value, per_term[0], per_term[1], per_term[2], lr, seconds, data_seconds,
                  network_seconds, bridge_seconds);
    std::string line = row;
    if (ranks > 1) {
      std::snprintf(row, sizeof(row), ",%.4f", collective_seconds);
      line += row;
    }
    log_rows.push_back(line);
    ++done;
    const double elapsed = SecondsSince(began);
    const int left = options.iterations - iteration - 1;
    if (done == 1 || left == 0 || done % 10 == 0) {
      report << "train: " << iteration + 1 << "/" << options.iterations << " loss " << loss_value
             << " (silhouette " << per_term[0] << ", keypoint graph " << per_term[1] << ", arap "
             << per_term[2] << "), " << ranks * batch * done / elapsed << " images/s"
             << StepTimes(data_seconds, network_seconds, bridge_seconds, collective_seconds, ranks)
             << ", ETA " << static_cast<int>(elapsed / done * left) << " s\n";
    }
    if ((iteration + 1) % options.checkpoint_every == 0 || left == 0) save(iteration + 1);
  }
  net->to(torch::kCPU);
  if (group.main()) SaveFinalModel(options.out + "/defnet.pt", *net);
  return true;
}

}  // namespace deepcap
