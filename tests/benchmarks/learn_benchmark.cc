// A PoseNet training step on the CPU, split into the network (forward, backward, Adam) and the
// bridge (the Ceres energies of the batch through the EnergyPool, both threads): DDC actor,
// 14 cameras, L_kp with the global alignment + L_limit, batch 32, random images.
// Arguments: the input size (128, the CPU default; 256, the paper's) and the backbone depth.
// A DefNet training step's bridge (L_sil + L_kpg + L_arap of a batch of 16 at a quarter of the
// image's resolution, with every camera's silhouette or a subset of them) and its data (each
// sample's distance fields from the small masks).
// And monocular inference per frame (crop, network, alignment, skinning; image decoding not
// included), ResNet-18 at 128, an untrained network in a run folder made here, with and without
// DefNet (the 852-node graph).
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <random>
#include <thread>

#include "core/heap_reuse.h"
#include "io/graph_io.h"
#include "io/json_util.h"
#include "learn/defnet.h"
#include "learn/defnet_predictor.h"
#include "learn/energy_bridge.h"
#include "learn/posenet.h"
#include "learn/posenet_predictor.h"
#include "learn/silhouette_cache.h"
#include "losses/ddc_frame_scene.h"
#include "losses/keypoint_scene.h"

namespace deepcap {
namespace {

constexpr int kBatch = 32;

struct Batch {
  std::vector<FrameObservations> observations;
  std::vector<EnergySample> samples;
  std::unique_ptr<EnergyPool> pool;
  BridgeLayout layout;
  std::vector<double> mean;
};

const Batch& TheBatch() {
  static const Batch batch = [] {
    Batch b;
    const testing::DdcFrameScene& scene = *testing::DdcFrameScene::Get();
    std::mt19937 rng(1);
    const std::vector<Eigen::Vector3d> landmarks =
        testing::PosedLandmarks(*scene.character, scene.pose);
    for (int s = 0; s < kBatch; ++s) {
      FrameObservations o = testing::Detect(*scene.rig, landmarks, 2.0, 0.1, &rng);
      o.world_from_model = ModelFrameOfCamera(scene.rig->cameras[s % scene.rig->Size()]);
      b.observations.push_back(std::move(o));
    }
    for (const FrameObservations& o : b.observations) b.samples.push_back({&o});
    LossLayout layout;
    layout.keypoint_translation = KeypointTranslation::kGlobalAlignment;
    const int threads = std::max(1u, std::thread::hardware_concurrency());
    b.pool = std::make_unique<EnergyPool>(
        [&scene, layout, &b] {
          return std::make_unique<FrameEnergy>(*scene.character, nullptr, *scene.rig,
                                               b.observations[0], LossWeights(), kPoseTerms,
                                               layout);
        },
        threads);
    b.layout.indices = RegressedDofs(scene.character->skeleton);
    for (int d : b.layout.indices) b.mean.push_back(scene.pose[d]);
    return b;
  }();
  return batch;
}

void BM_PoseNetTrainingStep(benchmark::State& state) {
  if (!testing::DdcFrameScene::Get()) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  torch::set_num_threads(std::max(1u, std::thread::hardware_concurrency()));
  KeepFreedHeapForReuse();
  const int input = static_cast<int>(state.range(0));
  const ResNetDepth depth = state.range(1) == 50 ? ResNetDepth::k50 : ResNetDepth::k18;
  const Batch& batch = TheBatch();
  torch::manual_seed(1);
  PoseNet net(depth, 64, batch.mean);
  torch::optim::Adam optimiser(net->parameters(), torch::optim::AdamOptions(1e-4));
  const torch::Tensor images = torch::randn({kBatch, 3, input, input});
  double bridge_seconds = 0, total_seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    optimiser.zero_grad();
    const torch::Tensor outputs = net->forward(images);
    const auto bridge_start = std::chrono::steady_clock::now();
    const torch::Tensor loss = EnergyLoss(outputs, batch.samples, batch.layout, batch.pool.get());
    bridge_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - bridge_start).count();
    loss.backward();  // the bridge's backward is a multiplication by the saved J^T r
    optimiser.step();
    total_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  state.counters["images_per_s"] =
      benchmark::Counter(kBatch * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["bridge_share"] = bridge_seconds / total_seconds;
  state.SetLabel(at::hasMKLDNN() ? "oneDNN" : "no oneDNN");
}
BENCHMARK(BM_PoseNetTrainingStep)
    ->Args({128, 18})
    ->Args({256, 50})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5.0);

// The DDC frame seen by the ring at a quarter resolution: per camera the small coverage mask and
// the scaled detections.
struct SmallFrame {
  Rig rig;
  std::vector<cv::Mat> masks;
  FrameObservations observations;  // keypoints and distance fields of every camera
};

const SmallFrame& TheSmallFrame() {
  static const SmallFrame frame = [] {
    const testing::DdcFrameScene& scene = *testing::DdcFrameScene::Get();
    SmallFrame f;
    f.rig = RigAtScale(*scene.rig, 0.25);
    FrameState truth(*scene.character, scene.graph.get(), f.rig);
    truth.parameters().dofs() = scene.pose;
    Rasterizer rasterizer;
    truth.Update();
    for (int c = 0; c < f.rig.Size(); ++c) {
      cv::Mat coverage;
      rasterizer.RenderCoverage(f.rig.cameras[c], scene.character->mesh.faces, truth.projected(c),
                                &coverage);
      f.masks.push_back(coverage);
      f.observations.distance_fields.emplace_back(coverage);
      std::vector<Eigen::Vector3d> keypoints;
      for (const Eigen::Vector3d& l : truth.landmarks_in_world()) {
        const Eigen::Vector2d p = f.rig.cameras[c].Project(l);
        keypoints.emplace_back(p.x() + 1.0, p.y(), 0.9);
      }
      f.observations.keypoints.push_back(keypoints);
    }
    return f;
  }();
  return frame;
}

void BM_DefNetBridge(benchmark::State& state) {
  const testing::DdcFrameScene* scene = testing::DdcFrameScene::Get();
  if (!scene) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  KeepFreedHeapForReuse();
  const SmallFrame& frame = TheSmallFrame();
  const int cameras = static_cast<int>(state.range(0)), batch = 16;
  std::vector<FrameObservations> observations(batch, frame.observations);
  for (FrameObservations& o : observations)
    for (int c = cameras; c < frame.rig.Size(); ++c) o.distance_fields[c] = DistanceField();
  LossWeights weights;
  weights.silhouette = weights.keypoint_graph = 16.0;
  weights.arap = 0.1;
  LossLayout layout;
  EnergyPool pool(
      [&] {
        return std::make_unique<FrameEnergy>(*scene->character, scene->graph.get(), frame.rig,
                                             frame.observations, weights, kDeformationTerms,
                                             layout);
      },
      std::max(1u, std::thread::hardware_concurrency()));
  std::vector<EnergySample> samples(batch);
  for (int b = 0; b < batch; ++b) {
    samples[b].observations = &observations[b];
    samples[b].dofs = scene->pose.data();
  }
  BridgeLayout bridge;
  bridge.groups = kDeformationGroups;
  for (int j = 0; j < 6 * scene->graph->NumNodes(); ++j) bridge.indices.push_back(j);
  torch::manual_seed(1);
  const torch::Tensor outputs = 0.01 * torch::randn({batch, 6 * scene->graph->NumNodes()});
  for (auto _ : state) benchmark::DoNotOptimize(EnergyLoss(outputs, samples, bridge, &pool));
  state.counters["samples_per_s"] =
      benchmark::Counter(batch * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DefNetBridge)->Arg(14)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

// One sample's distance fields (every camera) from the small masks, on one thread.
void BM_DefNetSampleDistanceFields(benchmark::State& state) {
  if (!testing::DdcFrameScene::Get()) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  const SmallFrame& frame = TheSmallFrame();
  for (auto _ : state)
    for (const cv::Mat& mask : frame.masks) benchmark::DoNotOptimize(DistanceField(mask));
  state.SetLabel(std::to_string(frame.masks[0].cols) + "x" + std::to_string(frame.masks[0].rows) +
                 " masks, 14 cameras");
}
BENCHMARK(BM_DefNetSampleDistanceFields)->Unit(benchmark::kMillisecond)->UseRealTime();

// Monocular capture per frame, end to end from the image: crop, PoseNet, alignment and skinning
// (and DefNet with the deformation layer). Args: DefNet (0/1), the ResNet depth, the input size
// and the frames per forward pass (infer --batch).
void BM_MonocularFrame(benchmark::State& state) {
  const testing::DdcFrameScene* scene = testing::DdcFrameScene::Get();
  if (!scene) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  torch::set_num_threads(std::max(1u, std::thread::hardware_concurrency()));
  KeepFreedHeapForReuse();
  const Character& character = *scene->character;
  const int depth = static_cast<int>(state.range(1)), input = static_cast<int>(state.range(2));
  const int batch = static_cast<int>(state.range(3));
  const ResNetDepth resnet = depth == 50   ? ResNetDepth::k50
                             : depth == 34 ? ResNetDepth::k34
                                           : ResNetDepth::k18;
  const std::string backbone = "resnet" + std::to_string(depth);
  const std::string run = testing::TempDir("learn_benchmark_run");
  const std::vector<int> regressed = RegressedDofs(character.skeleton);
  WriteJsonFile(
      run + "/run.json",
      {{"net", "posenet"},
       {"regressed_dofs", regressed},
       {"options",
        {{"backbone", backbone}, {"width", 64}, {"input", input}, {"crop_margin", 0.2}}}});
  torch::save(PoseNet(resnet, 64, std::vector<double>(regressed.size(), 0.0)), run + "/posenet.pt");
  PoseNetPredictor predictor(character, run);
  std::unique_ptr<DefNetPredictor> defnet;
  if (state.range(0)) {  // DefNet on the same crop, the 852-node graph
    const std::string defnet_run = testing::TempDir("learn_benchmark_defnet");
    WriteEmbeddedGraph(defnet_run + "/graph.json", *scene->graph);
    WriteJsonFile(defnet_run + "/run.json", {{"net", "defnet"},
                                             {"num_nodes", scene->graph->NumNodes()},
                                             {"backbone", backbone},
                                             {"width", 64},
                                             {"input", input},
                                             {"crop_margin", 0.2}});
    torch::save(DefNet(resnet, 64, scene->graph->NumNodes()), defnet_run + "/defnet.pt");
    defnet = std::make_unique<DefNetPredictor>(character, defnet_run);
  }
  const Camera& camera = scene->rig->cameras[0];
  std::vector<Eigen::Vector3d> detections;
  for (const Eigen::Vector3d& l : testing::PosedLandmarks(character, scene->pose)) {
    const Eigen::Vector2d p = camera.Project(l);
    detections.emplace_back(p.x(), p.y(), 0.9);
  }
  cv::Mat image(camera.height, camera.width, CV_8UC3), mask(camera.height, camera.width, CV_8U);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  mask.setTo(255);
  std::vector<MonocularPose> poses(batch);
  std::vector<MonocularPose*> pointers;
  for (MonocularPose& pose : poses) pointers.push_back(&pose);
  std::vector<std::vector<double>> node_euler, node_translation;
  double crop = 0, network = 0, alignment = 0, deformation = 0;
  for (auto _ : state) {
    for (MonocularPose& pose : poses) predictor.Crop(image, mask, detections, &pose);
    predictor.Regress(pointers);
    for (MonocularPose& pose : poses) predictor.Place(camera, detections, &pose);
    if (defnet)
      deformation += batch * defnet->DeformAll(camera, pointers, &node_euler, &node_translation);
    for (const MonocularPose& pose : poses) {
      crop += pose.crop_ms;
      network += pose.network_ms;
      alignment += pose.alignment_skinning_ms;
    }
  }
  const double n = static_cast<double>(state.iterations()) * batch;
  state.counters["frames_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["crop_ms"] = crop / n;
  state.counters["network_ms"] = network / n;
  state.counters["alignment_skinning_ms"] = alignment / n;
  if (defnet) state.counters["defnet_ms"] = deformation / n;
  state.SetLabel(backbone + ", " + std::to_string(input) + " px, batch " + std::to_string(batch) +
                 (defnet ? ", PoseNet + DefNet" : ", PoseNet"));
}
BENCHMARK(BM_MonocularFrame)
    ->ArgNames({"defnet", "depth", "input", "batch"})
    ->Args({0, 18, 128, 1})
    ->Args({1, 18, 128, 1})
    ->Args({0, 34, 128, 1})
    ->Args({0, 50, 128, 1})
    ->Args({0, 18, 256, 1})
    ->Args({1, 18, 256, 1})
    ->Args({0, 18, 128, 8})
    ->Args({1, 18, 128, 8})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace deepcap

BENCHMARK_MAIN();
