// Domain adaptation on a tiny synthetic sequence: the adapted run starts from the trained run's
// weights, sees only the input camera, and is a PoseNet run that inference uses.
#include "learn/posenet_adaptation.h"

#include <torch/torch.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "io/json_util.h"
#include "learn/posenet.h"
#include "learn/posenet_inference.h"
#include "learn/posenet_training.h"
#include "tiny_posenet_run.h"

namespace deepcap {
namespace {

// The largest absolute difference between the two runs' trainable parameters.
double MaxParameterDifference(const std::string& a, const std::string& b, int outputs) {
  PoseNet x(ResNetDepth::k18, 4, std::vector<double>(outputs, 0.0));
  PoseNet y(ResNetDepth::k18, 4, std::vector<double>(outputs, 0.0));
  LoadPoseNetRunWeights(a, x);
  LoadPoseNetRunWeights(b, y);
  double most = 0;
  const auto px = x->parameters(), py = y->parameters();
  for (size_t i = 0; i < px.size(); ++i)
    most = std::max(most, (px[i] - py[i]).abs().max().item<double>());
  return most;
}

TEST(PoseNetAdaptation, StartsFromTheRunAndSeesOnlyTheInputCamera) {
  if (!std::filesystem::exists(testing::DdcPath("ddc.character")))
    GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const std::string dir = testing::TempDir("posenet_adaptation");
  PoseNetTrainingOptions train = testing::TinyPoseNetRun(dir, "trained", 4);
  train.landmark_schedule = "0,1,2";
  std::ostringstream progress;
  ASSERT_TRUE(TrainPoseNet(train, progress));
  const int outputs =
      static_cast<int>(ReadJsonFile(train.out + "/run.json").at("regressed_dofs").size());

  PoseNetAdaptationOptions adapt;
  adapt.run = train.out;
  adapt.dataset = train.dataset;
  adapt.input_camera = "cam02";
  adapt.iterations = 3;
  adapt.batch = 4;
  adapt.threads = 2;
  adapt.out = dir + "/adapted";
  ASSERT_TRUE(AdaptPoseNet(adapt, progress));
  const nlohmann::json run = ReadJsonFile(adapt.out + "/run.json");
  EXPECT_EQ(run.at("options").at("init_run"), train.out);
  EXPECT_EQ(run.at("options").at("cameras"), "cam02");
  EXPECT_EQ(run.at("options").at("input"), 32);  // the trained run's network
  // Crops of the input camera only (4 frames).
  EXPECT_EQ(ReadJsonFile(adapt.out + "/crops.json").at("items"), 4);
  // A fine-tuning step moves the weights a little from the trained ones, far less than the
  // distance between two independently trained networks.
  const double moved = MaxParameterDifference(train.out, adapt.out, outputs);
  EXPECT_GT(moved, 0.0);
  PoseNetTrainingOptions other = train;
  other.out = dir + "/other";
  other.seed = 99;
  ASSERT_TRUE(TrainPoseNet(other, progress));
  EXPECT_LT(moved, 0.1 * MaxParameterDifference(train.out, other.out, outputs));

  InferPoseNet({adapt.out, adapt.dataset, "cam02", "", dir + "/pred"}, progress);
  EXPECT_TRUE(std::filesystem::exists(dir + "/pred/landmarks3d.json"));
  adapt.out = dir + "/bad";
  adapt.input_camera = "cam09";
  EXPECT_THROW(AdaptPoseNet(adapt, progress), Error);
  // Footage of another character is refused.
  nlohmann::json record = ReadJsonFile(train.out + "/run.json");
  record["character"] = "/elsewhere/other.character";
  WriteJsonFile(train.out + "/run.json", record);
  adapt.input_camera = "cam02";
  try {
    AdaptPoseNet(adapt, progress);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("other.character"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace deepcap
