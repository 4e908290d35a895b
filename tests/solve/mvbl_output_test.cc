#include "solve/mvbl_output.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "core/text_file.h"
#include "io/json_util.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

LandmarkSet TwoLandmarks() {
  LandmarkSet set;
  set.landmarks.push_back({"neck"});
  set.landmarks.push_back({"l_wrist"});
  return set;
}

// A shard's outputs with the given frames: values derived from the frame number.
MvblOutputs ShardOutputs(const std::vector<int>& frames, int nodes) {
  MvblOutputs outputs;
  outputs.deformation.num_nodes = nodes;
  for (int frame : frames) {
    MvblFrameResult result;
    result.dofs = Eigen::Vector3d(frame, 0.5, -0.25);
    result.translation = Eigen::Vector3d(frame, 2, 3);
    result.node_euler.assign(3 * nodes, 0.01 * frame);
    result.node_translation.assign(3 * nodes, -1.5 * frame - 1);
    result.cost_after = {{"keypoint", 0.5 * frame}};
    const std::vector<Eigen::Vector3d> landmarks = {Eigen::Vector3d(frame, 1, 2),
                                                    Eigen::Vector3d(frame, 3, 4)};
    const std::vector<Eigen::Vector3d> surface(4, Eigen::Vector3d(frame, -frame, 0.125));
    outputs.AddFrame(frame, result, MvblFrameReport(result), TwoLandmarks(), landmarks, surface);
  }
  return outputs;
}

TEST(MvblOutput, AddFrameFillsEveryOutput) {
  const MvblOutputs o = ShardOutputs({7}, 2);
  EXPECT_EQ(o.motion.frame_ids, std::vector<int>{7});
  EXPECT_EQ(o.deformation.frames.at(7).euler, Eigen::VectorXd::Constant(6, 0.07));
  EXPECT_EQ(o.meshes.frames.at(0).size(), 4u);
  EXPECT_EQ(o.landmarks.at(7)[1].first, "l_wrist");
  const nlohmann::json& entry = o.report["frames"]["7"];
  EXPECT_EQ(entry["translation_mm"], nlohmann::json({7.0, 2.0, 3.0}));
  EXPECT_EQ(entry["cost_after"]["keypoint"], 3.5);
  EXPECT_TRUE(entry["cost_before"].is_object());
  for (const char* key : {"pose_iterations", "deformation_iterations", "refinement_iterations"})
    EXPECT_TRUE(entry.contains(key)) << key;
  // The times apart (timings.json), so report.json is the same bytes in every run.
  for (const char* key : {"pose_seconds", "deformation_seconds", "refinement_seconds"}) {
    EXPECT_FALSE(entry.contains(key)) << key;
    EXPECT_TRUE(o.timings["frames"]["7"].contains(key)) << key;
  }
  // Without a graph there is no deformation.
  EXPECT_TRUE(ShardOutputs({7}, 0).deformation.frames.empty());
}

TEST(MvblOutput, MergeJoinsShardsInOrder) {
  const std::string dir = testing::TempDir("mvbl_merge");
  WriteMvblOutputs(dir + "/m0", ShardOutputs({0, 1}, 2));
  WriteMvblOutputs(dir + "/m1", ShardOutputs({2, 3, 4}, 2));
  const MvblOutputs merged = MergeMvblOutputs({dir + "/m0", dir + "/m1"});
  const MvblOutputs whole = ShardOutputs({0, 1, 2, 3, 4}, 2);
  EXPECT_EQ(merged.motion.frame_ids, whole.motion.frame_ids);
  ASSERT_EQ(merged.motion.NumFrames(), 5);
  for (int f = 0; f < 5; ++f) EXPECT_EQ(merged.motion.frames[f], whole.motion.frames[f]);
  EXPECT_EQ(merged.meshes.frame_ids, whole.meshes.frame_ids);
  EXPECT_EQ(merged.meshes.frames, whole.meshes.frames);
  EXPECT_EQ(merged.deformation.num_nodes, 2);
  ASSERT_EQ(merged.deformation.frames.size(), 5u);
  EXPECT_EQ(merged.deformation.frames.at(3).translation, Eigen::VectorXd::Constant(6, -5.5));
  // Landmarks as read back (points_json orders a frame's points by name).
  WriteMvblOutputs(dir + "/whole", whole);
  EXPECT_EQ(merged.landmarks, ReadFramePoints(dir + "/whole/landmarks3d.json"));
  EXPECT_EQ(merged.landmarks.size(), 5u);
  EXPECT_EQ(merged.report, whole.report);  // "frames" only: the merge adds no note
  EXPECT_EQ(merged.timings, whole.timings);

  // Written, the merge is byte for byte what one run over all frames writes (but for the order
  // of a frame's landmarks).
  WriteMvblOutputs(dir + "/m", merged);
  for (const char* file :
       {"motion.motion", "deformation.json", "meshes.meshes", "report.json", "timings.json"})
    EXPECT_EQ(ReadFileToString(dir + "/m/" + file), ReadFileToString(dir + "/whole/" + file))
        << file;
}

TEST(MvblOutput, MergeWithoutGraphAndWithAMissingFile) {
  const std::string dir = testing::TempDir("mvbl_merge_bad");
  WriteMvblOutputs(dir + "/m0", ShardOutputs({0}, 0));
  EXPECT_FALSE(std::filesystem::exists(dir + "/m0/deformation.json"));
  EXPECT_EQ(MergeMvblOutputs({dir + "/m0"}).deformation.num_nodes, 0);
  std::filesystem::create_directories(dir + "/m1");
  try {
    MergeMvblOutputs({dir + "/m0", dir + "/m1"});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir + "/m1/motion.motion"));
  }
}

}  // namespace
}  // namespace deepcap
