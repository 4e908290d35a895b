#include "io/prediction_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "io/skeletool_motion.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

Motion TwoFrames() {
  Motion motion;
  motion.frame_ids = {4, 7};
  motion.frames = {Eigen::VectorXd::Constant(3, 0.1), Eigen::VectorXd::Constant(3, 0.2)};
  return motion;
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string ErrorOf(const std::string& dir, int dofs = 3) {
  try {
    ReadPredictionMotion(dir, dofs);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

void WriteSequence(const std::string& dir, double fps) {
  fs::create_directories(dir);
  SequenceInfo info;
  info.character = "x.character";
  info.fps = fps;
  info.frames = {4, 7};
  info.cameras = {"cam00"};
  WriteSequenceInfo(sequence_layout::InfoPath(dir), info);
}

TEST(PredictionIo, MvblTranslationsPlaceTheModel) {
  const std::string dir = testing::TempDir("prediction_mvbl");
  WriteSkeletoolMotion(dir + "/motion.motion", TwoFrames());
  WriteText(
      dir + "/report.json",
      R"({"frames": {"4": {"translation_mm": [1, 2, 3]}, "7": {"translation_mm": [4, 5, 6]}}})");
  const PredictionMotion p = ReadPredictionMotion(dir, 3);
  EXPECT_EQ(p.kind, "mvbl");
  EXPECT_EQ(p.motion.frame_ids, (std::vector<int>{4, 7}));
  ASSERT_EQ(p.world_from_model.size(), 2u);
  EXPECT_EQ(p.world_from_model[1].translation, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(p.world_from_model[1].rotation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(p.fps, 0.0);

  WriteText(dir + "/report.json", R"({"frames": {"4": {"translation_mm": [1, 2, 3]}}})");
  EXPECT_THAT(ErrorOf(dir), HasSubstr("report.json: expected an entry for frame 7"));
  WriteText(dir + "/report.json",
            R"({"frames": {"4": {"translation_mm": [1, 2]}, "7": {"translation_mm": [4, 5, 6]}}})");
  EXPECT_THAT(ErrorOf(dir), HasSubstr("report.json: expected frame 4's translation "
                                      "\"translation_mm\" as [x, y, z] (mm)"));
  EXPECT_THAT(ErrorOf(dir, 5), HasSubstr("motion.motion"));
}

TEST(PredictionIo, InferRotatesThenTranslatesAndFindsTheFrameRate) {
  const std::string root = testing::TempDir("prediction_infer");
  WriteSequence(root + "/seq", 50.0);
  const std::string dir = root + "/pred";
  fs::create_directories(dir);
  WriteSkeletoolMotion(dir + "/motion.motion", TwoFrames());
  const std::string report =
      R"({"format": "deepcap infer v1", "dataset": ")" + root +
      R"(/seq", "world_from_model_rotation": [[0, 0, 1], [0, 1, 0], [-1, 0, 0]],
      "frames": {"4": {"translation": [1, 2, 3]}, "7": {"translation": [4, 5, 6]}}})";
  WriteText(dir + "/report.json", report);
  const PredictionMotion p = ReadPredictionMotion(dir, 3);
  EXPECT_EQ(p.kind, "infer");
  EXPECT_EQ(p.fps, 50.0);
  Eigen::Matrix3d w;
  w << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  EXPECT_EQ(p.world_from_model[0].rotation, w);
  EXPECT_EQ(p.world_from_model[0].translation, Eigen::Vector3d(1, 2, 3));
  // mvbl's key is not infer's.
  WriteText(dir + "/report.json", R"({"format": "deepcap infer v1",
      "world_from_model_rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
      "frames": {"4": {"translation_mm": [1, 2, 3]}, "7": {"translation_mm": [4, 5, 6]}}})");
  EXPECT_THAT(ErrorOf(dir), HasSubstr("\"translation\""));
  WriteText(dir + "/report.json", R"({"format": "deepcap infer v1",
      "world_from_model_rotation": [[2, 0, 0], [0, 1, 0], [0, 0, 1]], "frames": {}})");
  EXPECT_THAT(ErrorOf(dir), HasSubstr("expected \"world_from_model_rotation\", a 3x3 rotation"));
}

TEST(PredictionIo, GroundTruthIsWorldAlready) {
  const std::string root = testing::TempDir("prediction_gt");
  WriteSequence(root, 30.0);
  fs::create_directories(root + "/gt");
  WriteSkeletoolMotion(root + "/gt/motion.motion", TwoFrames());
  const PredictionMotion p = ReadPredictionMotion(root + "/gt", 3);
  EXPECT_EQ(p.kind, "ground truth");
  EXPECT_EQ(p.fps, 30.0);
  ASSERT_EQ(p.world_from_model.size(), 2u);
  EXPECT_EQ(p.world_from_model[0].translation, Eigen::Vector3d::Zero());

  // Meshes must be of the same frames.
  MeshSequence meshes;
  meshes.frame_ids = {4, 7};
  meshes.frames = {{Eigen::Vector3d(1, 2, 3)}, {Eigen::Vector3d(4, 5, 6)}};
  WriteSkeletoolMeshes(root + "/gt/meshes.meshes", meshes);
  EXPECT_EQ(ReadPredictionMeshes(root + "/gt", p.motion, 1).frames[1][0], Eigen::Vector3d(4, 5, 6));
  meshes.frame_ids = {4, 8};
  WriteSkeletoolMeshes(root + "/gt/meshes.meshes", meshes);
  try {
    ReadPredictionMeshes(root + "/gt", p.motion, 1);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("meshes.meshes: expected the frames of motion.motion"));
  }
}

TEST(PredictionIo, RefusesFoldersThatSayNothingOfTheWorld) {
  const std::string dir = testing::TempDir("prediction_none") + "/loose";
  EXPECT_THAT(ErrorOf(dir), HasSubstr("loose: expected a prediction folder (not found)"));
  fs::create_directories(dir);
  EXPECT_THAT(ErrorOf(dir), HasSubstr("motion.motion"));
  WriteSkeletoolMotion(dir + "/motion.motion", TwoFrames());
  EXPECT_THAT(ErrorOf(dir), HasSubstr("report.json: not found; expected a prediction folder of "
                                      "mvbl or infer"));
}

}  // namespace
}  // namespace deepcap
