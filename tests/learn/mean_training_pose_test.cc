#include "learn/mean_training_pose.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "losses/ddc_frame_scene.h"
#include "losses/keypoint_scene.h"

namespace deepcap {
namespace {

double MeanDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]).norm();
  return sum / a.size();
}

// Three frames that show one pose: the mean of their MVBL fits is that pose (up to what the
// landmarks do not observe), with the root chain at rest.
TEST(MeanTrainingPose, IsThePoseTheFramesShowWithTheRootAtRest) {
  const testing::DdcFrameScene* scene = testing::DdcFrameScene::Get();
  if (!scene) GTEST_SKIP() << "shared DDC data not found";
  const Character& character = *scene->character;
  std::mt19937 rng(3);
  const std::vector<Eigen::Vector3d> truth = testing::PosedLandmarks(character, scene->pose);
  std::vector<FrameObservations> frames;
  for (int f = 0; f < 3; ++f) frames.push_back(testing::Detect(*scene->rig, truth, 1.0, 0.0, &rng));
  std::ostringstream progress;
  const Eigen::VectorXd mean = MeanTrainingPose(character, *scene->rig, frames, 3, progress);
  EXPECT_NE(progress.str().find("3 of 3"), std::string::npos) << progress.str();
  const std::vector<int> root = RootChainDofs(character.skeleton);
  ASSERT_FALSE(root.empty());
  for (int d : root) EXPECT_EQ(mean[d], character.rest_dofs[d]) << d;

  // Placed with the true root, the mean's landmarks are the truth's; the rest pose's are not.
  Eigen::VectorXd placed = mean, rest = character.rest_dofs;
  for (int d : root) placed[d] = rest[d] = scene->pose[d];
  const double mean_error = MeanDistance(testing::PosedLandmarks(character, placed), truth);
  const double rest_error = MeanDistance(testing::PosedLandmarks(character, rest), truth);
  EXPECT_LT(mean_error, 15.0);
  EXPECT_GT(rest_error, 4 * mean_error);

  // No frames: the rest pose.
  EXPECT_TRUE(
      MeanTrainingPose(character, *scene->rig, {}, 3, progress).isApprox(character.rest_dofs));
}

}  // namespace
}  // namespace deepcap
