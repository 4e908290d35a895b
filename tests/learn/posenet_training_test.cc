// deepcap train's library on a tiny synthetic sequence (3 cameras, 4 frames of the DDC actor)
// with a narrow network and small crops: the run's files, and a run stopped halfway and started
// again continuing exactly as an uninterrupted one.
#include "learn/posenet_training.h"

#include "learn/posenet_inference.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/text_file.h"
#include "io/json_util.h"
#include "io/points_json.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "tiny_posenet_run.h"

namespace deepcap {
namespace {

// log.csv's lines: the losses and learning rate (the seconds are in timing.csv).
std::vector<std::string> LossColumns(const std::string& log_csv) {
  std::ifstream in(log_csv);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return rows;
}

TEST(PoseNetTraining, ResumedRunContinuesExactlyAndWritesItsFiles) {
  if (!std::filesystem::exists(testing::DdcPath("ddc.character")))
    GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const std::string dir = testing::TempDir("posenet_training");
  PoseNetTrainingOptions options = testing::TinyPoseNetRun(dir, "whole", 6);
  options.checkpoint_every = 2;
  options.landmark_schedule = "0,2,4";
  options.seed = 5;
  std::ostringstream progress;
  ASSERT_TRUE(TrainPoseNet(options, progress));
  for (const char* file : {"run.json", "log.csv", "loss.png", "checkpoint.pt", "posenet.pt",
                           "crops.bin", "crops.json"})
    EXPECT_TRUE(std::filesystem::exists(options.out + "/" + file)) << file;
  EXPECT_NE(progress.str().find("ETA"), std::string::npos);
  const std::vector<std::string> whole = LossColumns(options.out + "/log.csv");
  ASSERT_EQ(whole.size(), 7u);  // header + 6 iterations
  EXPECT_EQ(whole[0], "iteration,loss_total,keypoint,limit,lr");
  const std::vector<std::string> timing = LossColumns(options.out + "/timing.csv");
  ASSERT_EQ(timing.size(), 7u);
  EXPECT_EQ(timing[0], "iteration,seconds");
  EXPECT_EQ(timing[6].substr(0, 2), "5,");
  // The record holds the head's starting pose (the mean MVBL pose of the training frames).
  const nlohmann::json run = ReadJsonFile(options.out + "/run.json");
  EXPECT_EQ(run.at("initial_pose").size(), 107u);
  EXPECT_EQ(run.at("options").at("mean_pose_frames"), 100);

  options.out = dir + "/stopped";
  options.stop_after = 3;  // killed after iteration 3; the last checkpoint is at 2
  EXPECT_FALSE(TrainPoseNet(options, progress));
  // A run still in training infers with its last checkpoint's model.
  InferPoseNet({options.out, options.dataset, "cam01", "", dir + "/partial"}, progress);
  EXPECT_EQ(ReadJsonFile(dir + "/partial/report.json")["checkpoint_iteration"], 2);
  options.stop_after = -1;
  ASSERT_TRUE(TrainPoseNet(options, progress));
  EXPECT_NE(progress.str().find("resuming"), std::string::npos);
  EXPECT_EQ(LossColumns(options.out + "/log.csv"), whole);
  EXPECT_EQ(LossColumns(options.out + "/timing.csv").size(), 7u);  // the resumed rows kept too
  // Byte for byte the uninterrupted run's model and checkpoint (Adam's state saved by
  // parameter position, not by address; the archive written from memory, not named after a
  // temporary file).
  for (const char* file : {"posenet.pt", "checkpoint.pt", "log.csv", "loss.png"})
    EXPECT_EQ(ReadFileToString(options.out + "/" + file), ReadFileToString(dir + "/whole/" + file))
        << file;

  // Monocular inference from the run: every frame, in eval's layout, placed by the one
  // camera's global alignment (the landmarks' centroid projects onto the detections').
  PoseNetInferenceOptions infer;
  infer.run = dir + "/whole";
  infer.dataset = options.dataset;
  infer.input_camera = "cam01";
  infer.out = dir + "/pred";
  InferPoseNet(infer, progress);
  const Sequence sequence = Sequence::Open(options.dataset);
  const FramePoints landmarks = ReadFramePoints(infer.out + "/landmarks3d.json");
  ASSERT_EQ(landmarks.size(), sequence.info().frames.size());
  EXPECT_EQ(ReadSkeletoolMeshes(infer.out + "/meshes.meshes").frames.size(), landmarks.size());
  const nlohmann::json report = ReadJsonFile(infer.out + "/report.json");
  EXPECT_EQ(report["input_camera"], "cam01");
  EXPECT_GT(report["frames"].begin()->at("network_ms").get<double>(), 0.0);
  const Camera& camera = sequence.rig().cameras[1];
  for (const auto& [frame, named] : landmarks) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& [name, p] : named) centroid += p / named.size();
    EXPECT_GT(camera.Depth(centroid), 1000.0) << "frame " << frame;
    const Eigen::Vector2d pixel = camera.Project(centroid);
    EXPECT_TRUE(pixel.x() > 0 && pixel.x() < camera.width && pixel.y() > 0 &&
                pixel.y() < camera.height)
        << "frame " << frame << ": " << pixel.transpose();
  }
  EXPECT_THROW(InferPoseNet({infer.run, infer.dataset, "nope", "", infer.out}, progress), Error);

  // The same folder with other options is refused.
  options.lr = 1e-3;
  EXPECT_THROW(TrainPoseNet(options, progress), Error);
}

}  // namespace
}  // namespace deepcap
