// The frame energy as network training uses it, DDC actor, 852-node graph, the 14-camera ring,
// one thread: per sample, re-target a built energy to the sample's observations (another input
// camera every time) and evaluate cost and gradient.
//  - PoseTraining: L_kp (global alignment, world_from_model = R_c'^T) + L_limit, w.r.t. the DOFs;
//  - DeformationTraining: L_sil + L_kpg + L_arap w.r.t. A and T, the model (deformation layer,
//    projections, rasterised boundary sets in 14 cameras) re-evaluated at every sample;
//  - DeformationModel: that model evaluation alone (the rest of a deformation sample is the
//    functors and the J^T r accumulation);
//  - MvblAllTermsGradient: all five terms in the MVBL's layout, gradient w.r.t. A and T.
#include <benchmark/benchmark.h>

#include <random>

#include "losses/ddc_frame_scene.h"
#include "losses/frame_energy.h"
#include "losses/keypoint_scene.h"

namespace deepcap {
namespace {

// Observations of a randomly deformed truth from input camera `camera`, the body at the centre.
struct Samples {
  std::vector<FrameObservations> observations;
  std::vector<Eigen::Vector3d> translations;
};

const Samples& TrainingSamples() {
  static const Samples samples = [] {
    Samples s;
    const testing::DdcFrameScene& scene = *testing::DdcFrameScene::Get();
    std::mt19937 rng(5);
    std::normal_distribution<double> n;
    for (int camera = 0; camera < scene.rig->Size(); ++camera) {
      FrameState truth(*scene.character, scene.graph.get(), *scene.rig);
      truth.parameters().dofs() = scene.pose;
      truth.Update();
      const Eigen::Vector3d centre = testing::Centroid(truth.vertices_in_world());
      truth.SetWorldFromModel(ModelFrameOfCamera(scene.rig->cameras[camera]));
      for (double& t : truth.parameters().node_translation()) t = 5 * n(rng);
      truth.Update();
      truth.parameters().translation() = centre - testing::Centroid(truth.vertices_in_world());
      FrameObservations o = scene.Observe(&truth, 2.0);
      o.world_from_model = truth.world_from_model();
      o.input_camera = camera;
      s.observations.push_back(std::move(o));
      s.translations.push_back(truth.parameters().translation());
    }
    return s;
  }();
  return samples;
}

bool HaveData(benchmark::State& state) {
  if (testing::DdcFrameScene::Get()) return true;
  state.SkipWithError("shared DDC data not found");
  return false;
}

std::unique_ptr<FrameEnergy> MakeEnergy(unsigned terms, const LossLayout& layout,
                                        const LossWeights& weights = {}) {
  const testing::DdcFrameScene& scene = *testing::DdcFrameScene::Get();
  auto energy =
      std::make_unique<FrameEnergy>(*scene.character, scene.graph.get(), *scene.rig,
                                    TrainingSamples().observations[0], weights, terms, layout);
  energy->parameters().dofs() = scene.pose;
  return energy;
}

void BM_PoseTraining(benchmark::State& state) {
  if (!HaveData(state)) return;
  LossLayout layout;
  layout.keypoint_translation = KeypointTranslation::kGlobalAlignment;
  auto energy = MakeEnergy(kPoseTerms, layout);
  const Samples& samples = TrainingSamples();
  Eigen::VectorXd gradient;
  size_t i = 0;
  for (auto _ : state) {
    energy->SetObservations(samples.observations[i++ % samples.observations.size()]);
    benchmark::DoNotOptimize(energy->Evaluate(kDofsGroup, &gradient));
  }
}
BENCHMARK(BM_PoseTraining)->Unit(benchmark::kMicrosecond);

void BM_DeformationTraining(benchmark::State& state) {
  if (!HaveData(state)) return;
  auto energy = MakeEnergy(kDeformationTerms, {});
  const Samples& samples = TrainingSamples();
  Eigen::VectorXd gradient;
  size_t i = 0;
  int boundary = 0;
  for (auto _ : state) {
    const size_t s = i++ % samples.observations.size();
    energy->SetObservations(samples.observations[s]);
    energy->parameters().translation() = samples.translations[s];
    benchmark::DoNotOptimize(energy->Evaluate(kDeformationGroups, &gradient));
    boundary = 0;
    for (int c = 0; c < energy->state().rig().Size(); ++c)
      boundary += energy->state().boundary(c).size();
  }
  state.counters["boundary_vertices"] = boundary;
  state.counters["residual_blocks"] = energy->NumResidualBlocks();
}
BENCHMARK(BM_DeformationTraining)->Unit(benchmark::kMillisecond);

void BM_DeformationModel(benchmark::State& state) {
  if (!HaveData(state)) return;
  auto energy = MakeEnergy(kDeformationTerms, {});
  const Samples& samples = TrainingSamples();
  size_t i = 0;
  for (auto _ : state) {
    const size_t s = i++ % samples.observations.size();
    energy->SetObservations(samples.observations[s]);
    energy->parameters().translation() = samples.translations[s];
    energy->state().Update();
  }
}
BENCHMARK(BM_DeformationModel)->Unit(benchmark::kMillisecond);

void BM_MvblAllTermsGradient(benchmark::State& state) {
  if (!HaveData(state)) return;
  LossLayout layout;
  layout.silhouette_rows = 4;
  auto energy = MakeEnergy(kPoseTerms | kDeformationTerms, layout);
  energy->SetObservations(TrainingSamples().observations[0]);
  energy->parameters().translation() = TrainingSamples().translations[0];
  Eigen::VectorXd gradient;
  int i = 0;
  for (auto _ : state) {
    // A new point each time, as in a solve, so nothing is cached.
    energy->parameters().node_translation()[0] = 1e-3 * (i++ % 7);
    benchmark::DoNotOptimize(energy->Evaluate(kDeformationGroups, &gradient));
  }
}
BENCHMARK(BM_MvblAllTermsGradient)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deepcap

BENCHMARK_MAIN();
