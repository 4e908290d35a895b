// Monocular inference (deepcap infer's library) on degenerate footage: a tiny PoseNet run on the
// small DDC sequence, then frames without detections, with NaN, Infinity and negative values in
// their OpenPose files, and with an empty mask.
#include "learn/posenet_inference.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/error.h"
#include "io/character_io.h"
#include "io/json_util.h"
#include "io/openpose.h"
#include "io/points_json.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "learn/posenet_training.h"
#include "tiny_posenet_run.h"

namespace deepcap {
namespace {

// Issue 15: the capture goes on, names what was degenerate per frame and writes every frame,
// finite (eval's protocol needs every frame). A frame without a usable detection holds the last
// prediction before it (the first frame: the first prediction); NaN, Infinity and negative
// values read as missing detections, named by landmark; an empty mask is named (the crop keeps
// its background instead of going black).
TEST(PoseNetInference, DegenerateFramesAreHeldOrNamedAndEveryOutputIsFinite) {
  if (!std::filesystem::exists(testing::DdcPath("ddc.character")))
    GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const std::string dir = testing::TempDir("posenet_inference_degenerate");
  PoseNetTrainingOptions train;
  std::ostringstream progress;
  ASSERT_TRUE(testing::TrainTinyPoseNet(dir, "run", 2, progress, &train));
  const Sequence sequence = Sequence::Open(train.dataset);
  CharacterOptions character_options;
  character_options.landmarks_path = sequence.LandmarksPath();
  const Character character = LoadCharacter(sequence.CharacterPath(), character_options);

  WriteOpenPoseJson(sequence.KeypointsPath(0, 40), {});  // nobody in the first frame
  WriteOpenPoseJson(sequence.KeypointsPath(0, 42), {});
  // Frame 41: BODY_25 keypoints 2, 3 and 4 (right arm) spelled as Python's json writes them.
  const std::vector<PersonKeypoints> people = ReadOpenPoseJson(sequence.KeypointsPath(0, 41));
  ASSERT_EQ(people.size(), 1u);
  std::string flat;
  for (int k = 0; k < kBody25Count; ++k) {
    const Eigen::Vector3d& p = people[0].keypoints[k];
    const std::string xyc[3] = {std::to_string(p[0]), std::to_string(p[1]), std::to_string(p[2])};
    const std::string values = k == 2   ? "NaN," + xyc[1] + "," + xyc[2]
                               : k == 3 ? xyc[0] + ",-Infinity," + xyc[2]
                               : k == 4 ? xyc[0] + "," + xyc[1] + ",-0.5"
                                        : xyc[0] + "," + xyc[1] + "," + xyc[2];
    flat += (k ? "," : "") + values;
  }
  std::ofstream(sequence.KeypointsPath(0, 41))
      << R"({"version":1.3,"people":[{"pose_keypoints_2d":[)" << flat << "]}]}";
  std::vector<std::string> invalid;
  for (int m = 0; m < character.landmarks.Size(); ++m) {
    const int index = character.landmarks.landmarks[m].openpose_index;
    if (index >= 2 && index <= 4)
      invalid.push_back("invalid_keypoint:cam00/landmark " + std::to_string(m));
  }
  ASSERT_EQ(invalid.size(), 3u);
  const Camera& camera = sequence.rig().cameras[0];
  ASSERT_TRUE(cv::imwrite(sequence.MaskPath(0, 43),
                          cv::Mat(camera.height, camera.width, CV_8U, cv::Scalar(0))));

  PoseNetInferenceOptions infer;
  infer.run = train.out;
  infer.dataset = train.dataset;
  infer.input_camera = "cam00";
  infer.out = dir + "/pred";
  InferPoseNet(infer, progress);
  const nlohmann::json report = ReadJsonFile(infer.out + "/report.json");
  const nlohmann::json& frames = report.at("frames");
  EXPECT_EQ(frames.at("40").at("status"), "held");
  EXPECT_EQ(frames.at("40").at("held_from"), 41);
  EXPECT_EQ(frames.at("40").at("warnings"), nlohmann::json({"no_detections"}));
  EXPECT_EQ(frames.at("41").at("status"), "predicted");
  EXPECT_EQ(frames.at("41").at("warnings"), nlohmann::json(invalid));
  EXPECT_EQ(frames.at("42").at("status"), "held");
  EXPECT_EQ(frames.at("42").at("held_from"), 41);
  EXPECT_EQ(frames.at("43").at("status"), "predicted");
  EXPECT_EQ(frames.at("43").at("warnings"), nlohmann::json({"empty_mask:cam00"}));
  EXPECT_EQ(report.at("skipped_frames"), nlohmann::json({40, 42}));
  EXPECT_EQ(frames.at("40").at("translation"), frames.at("41").at("translation"));

  const FramePoints landmarks = ReadFramePoints(infer.out + "/landmarks3d.json");
  ASSERT_EQ(landmarks.size(), 4u);
  for (const auto& [frame, named] : landmarks)
    for (const auto& [name, p] : named) EXPECT_TRUE(p.allFinite()) << frame << " " << name;
  for (size_t m = 0; m < landmarks.at(41).size(); ++m) {
    EXPECT_EQ(landmarks.at(40)[m].second, landmarks.at(41)[m].second);
    EXPECT_EQ(landmarks.at(42)[m].second, landmarks.at(41)[m].second);
  }
  const MeshSequence meshes = ReadSkeletoolMeshes(infer.out + "/meshes.meshes");
  EXPECT_EQ(meshes.frame_ids, (std::vector<int>{40, 41, 42, 43}));
  for (const auto& frame : meshes.frames)
    for (const Eigen::Vector3d& v : frame) ASSERT_TRUE(v.allFinite());
}

// With no usable detection in any selected frame there is nothing to capture: one error naming
// the camera, before any output is written.
TEST(PoseNetInference, NoFrameWithDetectionsIsAnError) {
  if (!std::filesystem::exists(testing::DdcPath("ddc.character")))
    GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const std::string dir = testing::TempDir("posenet_inference_nothing");
  PoseNetTrainingOptions train;
  std::ostringstream progress;
  ASSERT_TRUE(testing::TrainTinyPoseNet(dir, "run", 1, progress, &train));
  const Sequence sequence = Sequence::Open(train.dataset);
  WriteOpenPoseJson(sequence.KeypointsPath(1, 41), {});
  PoseNetInferenceOptions infer;
  infer.run = train.out;
  infer.dataset = train.dataset;
  infer.input_camera = "cam01";
  infer.frames = "41";
  infer.out = dir + "/pred";
  try {
    InferPoseNet(infer, progress);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "infer: no frame of " + train.dataset +
                                         " has a usable detection in camera cam01 (1 frames read)");
  }
  EXPECT_FALSE(std::filesystem::exists(infer.out + "/report.json"));
}

}  // namespace
}  // namespace deepcap
