#include "eval/pose_metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

// A T-pose-like skeleton in mm, pelvis at (0, 1000, 0).
EvalJoints GroundTruth() {
  EvalJoints j;
  j[14] = {0, 1000, 0};    // pelvis
  j[15] = {0, 1250, 0};    // spine
  j[1] = {0, 1500, 0};     // neck
  j[16] = {0, 1600, 0};    // head
  j[0] = {0, 1750, 0};     // head_top
  j[2] = {-200, 1450, 0};  // r_shoulder
  j[3] = {-450, 1450, 0};  // r_elbow
  j[4] = {-700, 1450, 0};  // r_wrist
  j[5] = {200, 1450, 0};   // l_shoulder
  j[6] = {450, 1450, 0};   // l_elbow
  j[7] = {700, 1450, 0};   // l_wrist
  j[8] = {-100, 950, 0};   // r_hip
  j[9] = {-100, 500, 0};   // r_knee
  j[10] = {-100, 80, 0};   // r_ankle
  j[11] = {100, 950, 0};   // l_hip
  j[12] = {100, 500, 0};   // l_knee
  j[13] = {100, 80, 0};    // l_ankle
  return j;
}

TEST(PoseMetrics, PckAndAucOfKnownErrors) {
  const std::vector<double> errors = {3, 12, 148, 152};
  EXPECT_DOUBLE_EQ(PckPercent(errors, 150), 75.0);
  EXPECT_DOUBLE_EQ(PckPercent(errors, 0), 0.0);
  // Below t = 0: 0; t = 5, 10: 1; t = 15..145 (27 thresholds): 2; t = 150: 3 -> 59 of 4 x 31.
  EXPECT_NEAR(AucPercent(errors), 100.0 * 59 / 124, 1e-12);
  // A perfect prediction: everything below every threshold but 0.
  EXPECT_NEAR(AucPercent({0, 0, 0}), 100.0 * 30 / 31, 1e-12);
  EXPECT_EQ(PckThresholds().size(), 31u);
  EXPECT_EQ(PckThresholds().back(), 150.0);
}

TEST(PoseMetrics, ScaledAndShiftedPredictionIsPerfectAfterRescaling) {
  const EvalJoints gt = GroundTruth();
  EvalJoints predicted;
  const Eigen::Vector3d shift(30, 40, 0);  // GLE 50 mm
  for (int j = 0; j < kNumEvalJoints; ++j) {
    predicted[j] = gt[14] + 1.2 * (gt[j] - gt[14]) + shift;
  }
  const PoseFrameMetrics m = EvaluatePoseFrame(7, predicted, gt, JointSet::k17);
  EXPECT_EQ(m.frame, 7);
  EXPECT_NEAR(m.gle_mm, 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.pck, 100.0);
  EXPECT_NEAR(m.auc, 100.0 * 30 / 31, 1e-12);
  EXPECT_NEAR(m.mpjpe_pa_mm, 0.0, 1e-9);
  EXPECT_EQ(m.errors_mm.size(), 17u);
}

TEST(PoseMetrics, BentForearmErrorOnlyAtTheWrist) {
  const EvalJoints gt = GroundTruth();
  EvalJoints predicted = gt;
  // Right forearm points down instead of sideways, and is too long: rescaled it is 250 mm long,
  // so the wrist is 250 * sqrt(2) mm off; no other joint moves.
  predicted[4] = gt[3] + Eigen::Vector3d(0, -400, 0);
  const PoseFrameMetrics m = EvaluatePoseFrame(0, predicted, gt, JointSet::k14);
  ASSERT_EQ(m.errors_mm.size(), 14u);
  for (int j = 0; j < 14; ++j) {
    EXPECT_NEAR(m.errors_mm[j], j == 4 ? 250 * std::sqrt(2.0) : 0.0, 1e-9) << j;
  }
  EXPECT_NEAR(m.pck, 100.0 * 13 / 14, 1e-12);
  EXPECT_NEAR(m.auc, 100.0 * 13 * 30 / (14 * 31), 1e-12);
  EXPECT_EQ(m.gle_mm, 0.0);
  EXPECT_GT(m.mpjpe_pa_mm, 0.0);
}

TEST(PoseMetrics, RescalingKeepsDirectionsAndTakesLengths) {
  const EvalJoints gt = GroundTruth();
  EvalJoints predicted = gt;
  predicted[13] = gt[12] + Eigen::Vector3d(0, -900, 0);  // l_shin twice as long, same direction
  const EvalJoints rescaled = RescaleToGroundTruth(predicted, gt);
  for (int j = 0; j < kNumEvalJoints; ++j) EXPECT_LT((rescaled[j] - gt[j]).norm(), 1e-9) << j;
}

TEST(PoseMetrics, SummaryAveragesFrames) {
  PoseFrameMetrics a, b;
  a.gle_mm = 10, a.pck = 100, a.auc = 90, a.mpjpe_pa_mm = 20, a.pck_curve.assign(31, 50.0);
  b.gle_mm = 30, b.pck = 50, b.auc = 40, b.mpjpe_pa_mm = 40, b.pck_curve.assign(31, 100.0);
  const PoseSummary s = SummarizePose({a, b});
  EXPECT_EQ(s.frames, 2);
  EXPECT_DOUBLE_EQ(s.gle_mm, 20);
  EXPECT_DOUBLE_EQ(s.pck, 75);
  EXPECT_DOUBLE_EQ(s.auc, 65);
  EXPECT_DOUBLE_EQ(s.mpjpe_pa_mm, 30);
  EXPECT_DOUBLE_EQ(s.pck_curve[3], 75);
  EXPECT_THROW(SummarizePose({}), Error);
}

TEST(PoseMetrics, GatherNamesTheMissingOrNonFiniteLandmarkAndFrame) {
  NamedPoints points;
  for (const std::string& name : EvalJointNames()) points.push_back({name, {1, 2, 3}});
  EXPECT_NO_THROW(GatherEvalJoints(points, 5, "pred.json"));
  NamedPoints missing(points.begin() + 1, points.end());
  try {
    GatherEvalJoints(missing, 5, "pred.json");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("pred.json"));
    EXPECT_THAT(e.what(), HasSubstr("frame 5"));
    EXPECT_THAT(e.what(), HasSubstr("head_top"));
  }
  points[9].second.y() = std::numeric_limits<double>::quiet_NaN();
  try {
    GatherEvalJoints(points, 8, "pred.json");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("frame 8"));
    EXPECT_THAT(e.what(), HasSubstr("r_knee"));
    EXPECT_THAT(e.what(), HasSubstr("not finite"));
  }
}

TEST(PoseMetrics, JointSetFromCount) {
  EXPECT_EQ(JointSetFromCount(14), JointSet::k14);
  EXPECT_EQ(JointSetFromCount(17), JointSet::k17);
  EXPECT_THROW(JointSetFromCount(15), Error);
}

}  // namespace
}  // namespace deepcap
