// The sparse keypoint loss with its analytic Jacobian: 14 cameras x 21 landmarks on the DDC
// character (107 DOFs), in both translation modes. Goal: <= 50 us per value + Jacobian.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <random>

#include "io/character_io.h"
#include "losses/keypoint_cost.h"
#include "losses/keypoint_scene.h"
#include "losses/limit_cost.h"

namespace deepcap {
namespace {

const std::string kDdc = std::string(DEEPCAP_SHARED_DIR) + "/data/ddc/";

struct Scene {
  Character character;
  Rig rig;
  Eigen::VectorXd dofs;
  FrameObservations observations;
};

const Scene* LoadScene() {
  static std::unique_ptr<Scene> scene;
  if (!scene && std::filesystem::exists(kDdc + "ddc.character")) {
    scene = std::make_unique<Scene>();
    scene->character = LoadCharacter(kDdc + "ddc.character");
    scene->rig = testing::MakeRingRig(
        testing::Centroid(testing::PosedLandmarks(scene->character, scene->character.rest_dofs)));
    std::mt19937 rng(1);
    const Eigen::VectorXd truth = testing::RandomPose(scene->character, 0.3, &rng);
    scene->observations = testing::Detect(
        scene->rig, testing::PosedLandmarks(scene->character, truth), 2.0, 0.1, &rng);
    scene->dofs = testing::RandomPose(scene->character, 0.3, &rng);
  }
  return scene.get();
}

// state.range(0): 0 = translation block, 1 = global alignment; range(1): 1 = with Jacobians.
void BM_KeypointCost14x21(benchmark::State& state) {
  const Scene* scene = LoadScene();
  if (scene == nullptr) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  KeypointCostOptions options;
  options.translation = state.range(0) == 0 ? KeypointTranslation::kTranslationBlock
                                            : KeypointTranslation::kGlobalAlignment;
  const KeypointCost cost(scene->character.skeleton, scene->character.landmarks, scene->rig,
                          scene->observations, options);
  const Eigen::Vector3d t(5, -3, 2);
  const double* parameters[2] = {scene->dofs.data(), t.data()};
  std::vector<double> residuals(cost.num_residuals());
  std::vector<double> jacobian_dofs(cost.num_residuals() * scene->character.skeleton.NumDofs());
  std::vector<double> jacobian_t(cost.num_residuals() * 3);
  double* jacobians[2] = {jacobian_dofs.data(), jacobian_t.data()};
  const bool with_jacobians = state.range(1) == 1;
  for (auto _ : state) {
    const bool ok =
        cost.Evaluate(parameters, residuals.data(), with_jacobians ? jacobians : nullptr);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(residuals.data());
    benchmark::DoNotOptimize(jacobian_dofs.data());
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "translation block" : "global alignment") +
                 (with_jacobians ? ", value + Jacobian" : ", value only"));
}
BENCHMARK(BM_KeypointCost14x21)->ArgsProduct({{0, 1}, {0, 1}});

void BM_LimitCostDdc(benchmark::State& state) {
  const Scene* scene = LoadScene();
  if (scene == nullptr) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  const LimitCost cost(scene->character.skeleton);
  const double* parameters[1] = {scene->dofs.data()};
  std::vector<double> residuals(cost.num_residuals());
  std::vector<double> jacobian(cost.num_residuals() * scene->character.skeleton.NumDofs());
  double* jacobians[1] = {jacobian.data()};
  for (auto _ : state) {
    benchmark::DoNotOptimize(cost.Evaluate(parameters, residuals.data(), jacobians));
    benchmark::DoNotOptimize(jacobian.data());
  }
}
BENCHMARK(BM_LimitCostDdc);

}  // namespace
}  // namespace deepcap

BENCHMARK_MAIN();
