#include "eval/surface_metrics.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace deepcap {
namespace {

Camera TestCamera(const std::string& name, double x) {
  Camera camera;
  camera.name = name;
  camera.width = 100;
  camera.height = 80;
  Eigen::Matrix3d k;
  k << 100, 0, 50, 0, 100, 40, 0, 0, 1;
  camera.SetK(k);
  camera.cam_from_world.translation = Eigen::Vector3d(x, 0, 1000);
  return camera;
}

TEST(SurfaceMetrics, TranslatedSquareMatchesItsOwnRenderingInEveryView) {
  Rig rig;
  rig.cameras = {TestCamera("a", 0), TestCamera("b", 50)};
  const std::vector<Eigen::Vector3d> square = {
      {-100, -100, 0}, {100, -100, 0}, {100, 100, 0}, {-100, 100, 0}};
  const std::vector<Eigen::Vector3i> faces = {{0, 1, 2}, {0, 2, 3}};
  Rasterizer rasterizer;
  std::vector<cv::Mat> masks;
  for (const Camera& camera : rig.cameras) {
    std::vector<Eigen::Vector2d> projected;
    ProjectPoints(camera, square, &projected);
    cv::Mat coverage;
    rasterizer.RenderCoverage(camera, faces, projected, &coverage);
    ASSERT_GT(cv::countNonZero(coverage), 100);
    masks.push_back(coverage.clone());
  }
  std::vector<Eigen::Vector3d> shifted;
  const Eigen::Vector3d offset(70, -30, 0);
  for (const auto& v : square) shifted.push_back(v + offset);
  SurfaceEvaluator evaluator;
  const SurfaceFrameMetrics aligned = evaluator.Evaluate(3, rig, 1, faces, shifted, -offset, masks);
  EXPECT_EQ(aligned.frame, 3);
  EXPECT_DOUBLE_EQ(aligned.amv_iou, 100.0);
  EXPECT_DOUBLE_EQ(aligned.rv_iou, 100.0);
  EXPECT_DOUBLE_EQ(aligned.sv_iou, 100.0);
  const SurfaceFrameMetrics off =
      evaluator.Evaluate(3, rig, 1, faces, shifted, Eigen::Vector3d::Zero(), masks);
  EXPECT_LT(off.amv_iou, 60.0);
  EXPECT_DOUBLE_EQ(off.sv_iou, off.iou_per_camera[1]);
  EXPECT_DOUBLE_EQ(off.rv_iou, off.iou_per_camera[0]);
  const SurfaceSummary s = SummarizeSurface({aligned, off});
  EXPECT_DOUBLE_EQ(s.amv_iou, (100.0 + off.amv_iou) / 2);
  EXPECT_THROW(evaluator.Evaluate(3, rig, 2, faces, square, offset, masks), Error);
  EXPECT_THROW(evaluator.Evaluate(3, rig, 0, {{0, 1, 4}}, square, offset, masks), Error);
}

}  // namespace
}  // namespace deepcap
