// Forward kinematics of the DDC skeleton (173 joints, 107 DOFs), double and Jet.
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <filesystem>

#include "io/character_io.h"
#include "io/skeletool_motion.h"
#include "io/skeletool_skeleton.h"
#include "model/kinematics.h"

namespace deepcap {
namespace {

const std::string kDdc = std::string(DEEPCAP_SHARED_DIR) + "/data/ddc/";

void BM_ForwardKinematicsDdc(benchmark::State& state) {
  if (!std::filesystem::exists(kDdc + "ddc.skeleton")) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  const Skeleton skeleton = ReadSkeletoolSkeleton(kDdc + "ddc.skeleton");
  const Motion motion =
      ReadSkeletoolMotion(kDdc + "skeletoolToGTPose/poseAngles.motion", skeleton.NumDofs());
  std::vector<RigidTransformd> world_from_joint;
  int f = 0;
  for (auto _ : state) {
    ComputeWorldFromJoint(skeleton, motion.frames[f].data(), &world_from_joint);
    benchmark::DoNotOptimize(world_from_joint.data());
    f = (f + 1) % motion.NumFrames();
  }
}
BENCHMARK(BM_ForwardKinematicsDdc);

void BM_ForwardKinematicsDdcJet(benchmark::State& state) {
  if (!std::filesystem::exists(kDdc + "ddc.skeleton")) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  using Jet = ceres::Jet<double, 8>;
  const Skeleton skeleton = ReadSkeletoolSkeleton(kDdc + "ddc.skeleton");
  std::vector<Jet> dofs(skeleton.NumDofs(), Jet(0.1));
  for (int k = 0; k < 8; ++k) dofs[6 + k].v[k] = 1.0;
  std::vector<RigidTransform<Jet>> world_from_joint;
  for (auto _ : state) {
    ComputeWorldFromJoint(skeleton, dofs.data(), &world_from_joint);
    benchmark::DoNotOptimize(world_from_joint.data());
  }
}
BENCHMARK(BM_ForwardKinematicsDdcJet);

void BM_LoadDdcCharacter(benchmark::State& state) {
  if (!std::filesystem::exists(kDdc + "ddc.character")) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  for (auto _ : state) {
    Character character = LoadCharacter(kDdc + "ddc.character");
    benchmark::DoNotOptimize(character.mesh.vertices.data());
  }
  state.SetLabel("ddc.character with mesh, skin, rest pose, segmentation, landmarks");
}
BENCHMARK(BM_LoadDdcCharacter)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deepcap

BENCHMARK_MAIN();
