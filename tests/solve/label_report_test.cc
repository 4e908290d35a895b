#include "solve/label_report.h"

#include <gtest/gtest.h>

namespace deepcap {
namespace {

// Two cameras, two frames: camera 0 has an outlier and a swap in frame 10; camera 1 misses the
// person in frame 11, disagrees with its mask there and is off by (3, 4) px.
LabelReport TestReport() {
  LabelReport report;
  report.frames = {10, 11};
  report.cameras = {"cam00", "cam01"};
  report.items.assign(2, std::vector<CameraFrameLabels>(2));
  report.items[0][0].outlier_landmarks = {0};
  report.items[0][0].swapped_pairs = {{1, 2}};
  report.items[0][0].mask_iou = 91.5;
  report.items[1][1].missing_person = true;
  report.items[1][1].mask_disagrees = true;
  report.items[1][1].mask_iou = 40;
  report.camera_bias_px = {Eigen::Vector2d(0.5, 0), Eigen::Vector2d(3, 4)};
  report.camera_miscalibrated = {false, true};
  return report;
}

LandmarkSet TestLandmarks() {
  LandmarkSet set;
  for (const char* name : {"neck", "l_wrist", "r_wrist"}) set.landmarks.push_back({name});
  return set;
}

TEST(LabelReport, JsonNamesLandmarksAndFrames) {
  const nlohmann::json json = LabelReportToJson(TestReport(), TestLandmarks());
  EXPECT_EQ(json["frames"], nlohmann::json({10, 11}));
  const nlohmann::json& first = json["cameras"]["cam00"]["frames"]["10"];
  EXPECT_EQ(first["outliers"], nlohmann::json({"neck"}));
  EXPECT_EQ(first["swaps"], nlohmann::json::array({{"l_wrist", "r_wrist"}}));
  EXPECT_EQ(first["mask_iou"], 91.5);
  EXPECT_EQ(first["missing_person"], false);
  const nlohmann::json& clean = json["cameras"]["cam00"]["frames"]["11"];
  EXPECT_FALSE(clean.contains("outliers"));
  EXPECT_EQ(clean["mask_iou"], -1.0);
  const nlohmann::json& other = json["cameras"]["cam01"];
  EXPECT_EQ(other["frames"]["11"]["missing_person"], true);
  EXPECT_EQ(other["bias_px"], nlohmann::json({3.0, 4.0}));
  EXPECT_EQ(other["miscalibrated"], true);
}

TEST(LabelReport, TableCountsPerCamera) {
  EXPECT_EQ(FormatLabelTable(TestReport()),
            "camera      outliers   swaps  missing  bad masks    bias (px) calibration\n"
            "cam00              1       1        0          0          0.5 ok\n"
            "cam01              0       0        1          1          5.0 OFF\n");
}

}  // namespace
}  // namespace deepcap
