// Evaluation metrics: pose metrics over 1000 frames (target <= 1 s) and surface IoU of the DDC
// template at 1285 x 940 (target <= 20 ms per frame and camera), one core.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "eval/pose_metrics.h"
#include "eval/surface_metrics.h"
#include "io/mesh_io.h"
#include "render/render_test_util.h"

namespace deepcap {
namespace {

const std::string kDdc = std::string(DEEPCAP_SHARED_DIR) + "/data/ddc/";

void BM_PoseMetrics1000Frames(benchmark::State& state) {
  std::mt19937 random(1);
  std::normal_distribution<double> noise(0.0, 40.0);
  std::vector<EvalJoints> gt(1000), predicted(1000);
  for (int f = 0; f < 1000; ++f) {
    for (int j = 0; j < kNumEvalJoints; ++j) {
      gt[f][j] = Eigen::Vector3d(j * 37.0, 1000.0 + j * 53.0, f * 3.0);
      predicted[f][j] = gt[f][j] + Eigen::Vector3d(noise(random), noise(random), noise(random));
    }
  }
  for (auto _ : state) {
    std::vector<PoseFrameMetrics> frames;
    frames.reserve(1000);
    for (int f = 0; f < 1000; ++f) {
      frames.push_back(EvaluatePoseFrame(f, predicted[f], gt[f], JointSet::k17));
    }
    const PoseSummary summary = SummarizePose(frames);
    benchmark::DoNotOptimize(summary.pck_curve.data());
  }
}
BENCHMARK(BM_PoseMetrics1000Frames)->Unit(benchmark::kMillisecond);

// One frame, one camera: translate, project, rasterise, IoU against a mask.
void BM_SurfaceIouDdcOneCamera(benchmark::State& state) {
  if (!std::filesystem::exists(kDdc + "ddc.obj")) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  const Mesh mesh = ReadObj(kDdc + "ddc.obj");
  Rig rig;
  rig.cameras = {testing::DdcCamera(mesh.Bounds().center())};
  std::vector<Eigen::Vector2d> projected;
  ProjectPoints(rig.cameras[0], mesh.vertices, &projected);
  Rasterizer rasterizer;
  cv::Mat mask;
  rasterizer.RenderCoverage(rig.cameras[0], mesh.faces, projected, &mask);
  const std::vector<cv::Mat> masks = {mask.clone()};
  SurfaceEvaluator evaluator;
  double iou = 0;
  for (auto _ : state) {
    const SurfaceFrameMetrics m =
        evaluator.Evaluate(0, rig, 0, mesh.faces, mesh.vertices, Eigen::Vector3d(5, 0, 0), masks);
    iou = m.amv_iou;
    benchmark::ClobberMemory();
  }
  // The template moved 5 mm against its own silhouette keeps most of it.
  if (!(iou > 90.0 && iou < 100.0)) state.SkipWithError("unexpected IoU");
}
BENCHMARK(BM_SurfaceIouDdcOneCamera)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deepcap

BENCHMARK_MAIN();
