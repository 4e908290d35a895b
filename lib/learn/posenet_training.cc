#include "learn/posenet_training.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/frame_selection.h"
#include "core/heap_reuse.h"
#include "core/stopwatch.h"
#include "core/string_list.h"
#include "io/character_io.h"
#include "io/json_util.h"
#include "io/sequence.h"
#include "learn/crop.h"
#include "learn/crop_cache.h"
#include "learn/data_parallel.h"
#include "learn/energy_bridge.h"
#include "learn/landmark_schedule.h"
#include "learn/learning_rate.h"
#include "learn/mean_training_pose.h"
#include "learn/posenet.h"
#include "learn/posenet_input.h"
#include "learn/pretrained_weights.h"
#include "learn/training_checkpoint.h"
#include "learn/training_setup.h"
#include "solve/frame_observations_io.h"

namespace deepcap {
namespace {

using Clock = std::chrono::steady_clock;

// Options added later are recorded only when they differ from their defaults, so runs made
// before them still resume.
nlohmann::json OptionsToJson(const PoseNetTrainingOptions& o, int world_size) {
  nlohmann::json j = {{"dataset", o.dataset},
                      {"cameras", o.cameras},
                      {"frames", o.frames},
                      {"backbone", o.backbone},
                      {"width", o.width},
                      {"input", o.input},
                      {"iterations", o.iterations},
                      {"batch", o.batch},
                      {"lr", o.lr},
                      {"lr_schedule", o.lr_schedule},
                      {"landmark_schedule", o.landmark_schedule},
                      {"crop_margin", o.crop_margin},
                      {"augment", o.augment},
                      {"crop_jitter", {o.crop_scale_jitter, o.crop_shift_jitter}},
                      {"seed", o.seed},
                      {"checkpoint_every", o.checkpoint_every},
                      {"init", o.init},
                      {"mean_pose_frames", o.mean_pose_frames}};
  if (!o.init_run.empty()) j["init_run"] = o.init_run;
  if (!o.use_masks) j["use_masks"] = false;
  if (world_size > 1) j["world_size"] = world_size;
  return j;
}

}  // namespace

bool TrainPoseNet(const PoseNetTrainingOptions& options, std::ostream& progress) {
  if (options.dataset.empty()) throw Error("--dataset: expected a sequence folder");
  if (options.out.empty()) throw Error("--out: expected a run folder");
  if (options.iterations < 1 || options.batch < 1 || options.input < 16 || !(options.lr > 0))
    throw Error("train: expected iterations, batch >= 1, input >= 16 and lr > 0");
  if (!(options.crop_scale_jitter >= 0 && options.crop_scale_jitter < 1 &&
        options.crop_shift_jitter >= 0 && options.crop_shift_jitter < 1))
    throw Error("--crop_jitter: expected a zoom and a shift range in [0, 1)");
  CheckLearningRateSchedule(options.lr_schedule);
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
  const LandmarkSchedule schedule(character.landmarks,
                                  LandmarkSchedule::ParseStarts(options.landmark_schedule));
  const std::vector<int> frames = SelectSequenceFrames(sequence, options.frames);

  // The run's record; a run folder made with other options is refused. A fresh run finds the
  // head's starting pose first (a resumed one reads it from the checkpoint's model).
  if (!group.main()) WaitForRunFolder(group, options.out);
  std::filesystem::create_directories(options.out);
  const std::string run_path = options.out + "/run.json";
  const std::string checkpoint = options.out + "/checkpoint.pt";
  const std::vector<int> regressed = RegressedDofs(character.skeleton);
  nlohmann::json run = {{"format", "deepcap run v1"},
                        {"net", "posenet"},
                        {"character", sequence.CharacterPath()},
                        {"landmarks", sequence.LandmarksPath()},
                        {"regressed_dofs", regressed},
                        {"options", OptionsToJson(options, ranks)}};
  const bool fresh = CheckRunRecord(options.out, run["options"]);
  std::vector<FrameObservations> observations;
  for (int frame : frames)
    observations.push_back(ReadFrameObservations(sequence, frame, character.landmarks));
  const CropCache cache =
      BuildCropCache(sequence, frames, observations, options.input, options.crop_margin,
                     options.out, report, options.use_masks);
  if (cache.valid.empty()) throw Error(options.dataset + ": no training crop has detections");

  // (The other processes take rank 0's weights below.)
  const Eigen::VectorXd initial_pose =
      fresh && group.main() ? MeanTrainingPose(character, sequence.rig(), observations,
                                               options.mean_pose_frames, progress)
                            : character.rest_dofs;
  std::vector<double> mean_pose(regressed.size(), 0.0);
  for (size_t j = 0; j < regressed.size(); ++j) mean_pose[j] = initial_pose[regressed[j]];
  torch::manual_seed(options.seed);
  PoseNet net(ParseResNetDepth(options.backbone), options.width, mean_pose);
  if (fresh && group.main() && !options.init.empty()) {
    const PretrainedWeightsReport loaded = LoadPretrainedWeights(options.init, *net->backbone());
    progress << "train: " << loaded.loaded << " backbone tensors from " << options.init << " ("
             << loaded.ignored.size() << " in the file unused)\n";
    run["pretrained_tensors"] = loaded.loaded;
  }
  if (fresh && group.main() && !options.init_run.empty()) {
    try {
      LoadPoseNetRunWeights(options.init_run, net);
    } catch (const c10::Error& e) {
      throw Error(options.init_run + ": its PoseNet does not fit this run's (backbone, width, " +
                  "character): " + e.what_without_backtrace());
    }
    progress << "train: starting from the weights of " << options.init_run << "\n";
  }
  if (fresh && group.main()) {
    run["initial_pose"] =
        std::vector<double>(initial_pose.data(), initial_pose.data() + initial_pose.size());
    WriteJsonFile(run_path, run);
  }
  if (group.main()) group.Barrier();  // the folder is ready: the others read it now

  // The model, the optimiser and the energies.
  net->to(device);
  torch::optim::Adam optimiser(net->parameters(), torch::optim::AdamOptions(options.lr));
  LossLayout layout;
  layout.keypoint_translation = KeypointTranslation::kGlobalAlignment;
  EnergyPool pool(
      [&] {
        return std::make_unique<FrameEnergy>(character, nullptr, sequence.rig(), observations[0],
                                             LossWeights(), kPoseTerms, layout);
      },
      threads);
  BridgeLayout bridge;
  bridge.groups = kDofsGroup;
  bridge.indices = regressed;
  bridge.skip_failed_samples = true;
  std::mt19937_64 rng(options.seed);

  // Resume from the last checkpoint.
  int start = 0;
  if (!fresh) {
    start = LoadTrainingCheckpoint(checkpoint, *net, optimiser, &rng);
    report << "train: resuming " << options.out << " at iteration " << start << "\n";
  }
  if (ranks > 1) StartDataParallel(group, options.out, start, *net, net->backbone(), report);
  const std::string log_path = options.out + "/log.csv";
  std::vector<std::string> log_rows = ReadLogRows(log_path, start);
  // The log first: a kill between the two leaves it ahead of the checkpoint, which ReadLogRows
  // cuts back to; the other order lost the rows since the previous checkpoint.
  auto save = [&](int iteration) {
    if (!group.main()) return;
    if (ranks > 1) {
      WriteLogAndPlot(log_path,
                      "iteration,loss_total,keypoint,limit,lr,seconds,data_s,network_s,bridge_s,"
                      "allreduce_s",
                      log_rows, options.out + "/loss.png", /*timing_columns=*/5);
    } else {
      WriteLogAndPlot(log_path, "iteration,loss_total,keypoint,limit,lr,seconds", log_rows,
                      options.out + "/loss.png", /*timing_columns=*/1);
    }
    SaveTrainingCheckpoint(checkpoint, *net, optimiser, iteration, rng);
  };

  net->train();
  std::uniform_int_distribution<size_t> pick(0, cache.valid.size() - 1);
  const auto began = Clock::now();
  int done = 0;
  const int batch = options.batch;  // this process's share of the ranks * batch samples
  std::vector<EnergySample> samples(batch);
  std::vector<FrameObservations> batch_observations(batch);
  for (int iteration = start; iteration < options.iterations; ++iteration) {
    if (options.stop_after >= 0 && done == options.stop_after) return false;
    const auto step_start = Clock::now();
    const double collective_start = group.CollectiveSeconds();
    const std::vector<double> lambda = schedule.Weights(iteration);
    for (int t = 0; t < pool.NumThreads(); ++t) pool.energy(t).SetLandmarkWeights(lambda);
    std::vector<torch::Tensor> images;
    for (int combined = 0; combined < ranks * batch; ++combined) {
      // Every process draws the whole combined batch, as one process would; each keeps its slice.
      const int item = cache.valid[pick(rng)];
      const uint32_t jitter_seed = static_cast<uint32_t>(rng());
      if (combined / batch != group.rank()) continue;
      const int s = combined % batch;
      std::mt19937 jitter_rng(jitter_seed);
      images.push_back(CropToInput(
          AugmentCrop(cache.Crop(item), options.augment,
                      {options.crop_scale_jitter, options.crop_shift_jitter}, &jitter_rng)));
      const int camera = cache.items[item].camera;
      batch_observations[s] = observations[cache.items[item].frame_index];
      batch_observations[s].world_from_model = ModelFrameOfCamera(sequence.rig().cameras[camera]);
      batch_observations[s].input_camera = camera;
      samples[s] = EnergySample();
      samples[s].observations = &batch_observations[s];
    }
    const double data_seconds = SecondsSince(step_start);
    const double lr = LearningRate(options.lr_schedule, options.lr, iteration, options.iterations);
    SetAdamLearningRate(optimiser, lr);
    optimiser.zero_grad();
    auto mark = Clock::now();
    const torch::Tensor outputs = net->forward(torch::stack(images).to(device));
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
    const Eigen::VectorXd per_term = totals.terms / totals.evaluated;
    char row[320];
    std::snprintf(row, sizeof(row), "%d,%.9g,%.9g,%.9g,%g,%.4f", iteration, loss_value, per_term[0],
                  per_term[1], lr, seconds);
    std::string line = row;
    if (ranks > 1) {
      std::snprintf(row, sizeof(row), ",%.4f,%.4f,%.4f,%.4f", data_seconds, network_seconds,
                    bridge_seconds, collective_seconds);
      line += row;
    }
    log_rows.push_back(line);
    ++done;
    const double elapsed = SecondsSince(began);
    const int left = options.iterations - iteration - 1;
    if (done == 1 || left == 0 || done % 10 == 0) {
      report << "train: " << iteration + 1 << "/" << options.iterations << " loss " << loss_value
             << " (keypoint " << per_term[0] << ", limit " << per_term[1] << "), "
             << ranks * batch * done / elapsed << " images/s"
             << StepTimes(data_seconds, network_seconds, bridge_seconds, collective_seconds, ranks)
             << ", ETA " << static_cast<int>(elapsed / done * left) << " s\n";
    }
    if ((iteration + 1) % options.checkpoint_every == 0 || left == 0) save(iteration + 1);
  }
  net->to(torch::kCPU);
  if (group.main()) SaveFinalModel(options.out + "/posenet.pt", *net);
  return true;
}

}  // namespace deepcap
