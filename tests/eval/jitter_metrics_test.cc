#include "eval/jitter_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace deepcap {
namespace {

using Frames = std::vector<std::vector<Eigen::Vector3d>>;

TEST(JitterMetrics, AccelerationErrorByHand) {
  // Two vertices moving uniformly (zero acceleration); the prediction adds 3 mm in x to vertex 0
  // at frame 2 only. Frame 1: a_pred = (3,0,0) for vertex 0; frame 2: (-6,0,0); frame 3: (3,0,0).
  const std::vector<int> ids = {0, 1, 2, 3, 4};
  Frames gt, pred;
  for (int f : ids) {
    gt.push_back({Eigen::Vector3d(10.0 * f, 0, 0), Eigen::Vector3d(0, 5.0 * f, 1)});
    pred.push_back(gt.back());
  }
  pred[2][0].x() += 3;
  const AccelerationSummary s = EvaluateAcceleration(ids, pred, gt, 1);
  EXPECT_EQ(s.frames, 3);
  // Errors over 3 frames x 2 vertices: 3, 0, 6, 0, 3, 0.
  EXPECT_NEAR(s.error_mm, 12.0 / 6, 1e-12);
  EXPECT_NEAR(s.predicted_mm, 12.0 / 6, 1e-12);
  EXPECT_NEAR(s.ground_truth_mm, 0.0, 1e-12);
  // The truth accelerating the same way as the prediction: no error.
  const AccelerationSummary same = EvaluateAcceleration(ids, pred, pred, 1);
  EXPECT_NEAR(same.error_mm, 0.0, 1e-12);
  EXPECT_NEAR(same.ground_truth_mm, 2.0, 1e-12);
}

TEST(JitterMetrics, OnlyFramesWithBothNeighboursCount) {
  // Every 10th frame with 30 missing: only 10 (0,10,20) and 50 (40,50,60) have both neighbours.
  const std::vector<int> ids = {0, 10, 20, 40, 50, 60};
  Frames gt(ids.size(), {Eigen::Vector3d::Zero()}), pred = gt;
  pred[4][0] = Eigen::Vector3d(0, 0, 4);  // frame 50
  const AccelerationSummary s = EvaluateAcceleration(ids, pred, gt, 10);
  EXPECT_EQ(s.frames, 2);
  EXPECT_NEAR(s.error_mm, (0 + 8) / 2.0, 1e-12);
  EXPECT_EQ(EvaluateAcceleration({0, 10}, Frames(2, gt[0]), Frames(2, gt[0]), 10).frames, 0);
  EXPECT_TRUE(
      std::isnan(EvaluateAcceleration({0, 10}, Frames(2, gt[0]), Frames(2, gt[0]), 10).error_mm));
  Frames wrong = pred;
  wrong[1].push_back(Eigen::Vector3d::Zero());
  EXPECT_THROW(EvaluateAcceleration(ids, wrong, gt, 10), Error);
  EXPECT_THROW(EvaluateAcceleration(ids, pred, gt, 0), Error);
}

}  // namespace
}  // namespace deepcap
