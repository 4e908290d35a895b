#include "losses/energy_pool.h"

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "losses/ddc_frame_scene.h"
#include "losses/keypoint_scene.h"

namespace deepcap {
namespace {

// A sample that fails (the body behind a camera) is reported with its error while the others of
// the batch evaluate as on their own; the pool's threads are reused batch after batch.
TEST(EnergyPool, AFailingSampleIsReportedAndTheOthersEvaluate) {
  const testing::DdcFrameScene* scene = testing::DdcFrameScene::Get();
  if (!scene) GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const Character& character = *scene->character;
  const Rig& rig = *scene->rig;
  std::mt19937 rng(4);
  const Eigen::Vector3d centre = testing::Centroid(testing::PosedLandmarks(character, scene->pose));
  const FrameObservations observations =
      testing::Detect(rig, testing::PosedLandmarks(character, scene->pose), 1.0, 0.0, &rng);
  auto factory = [&] {
    return std::make_unique<FrameEnergy>(character, nullptr, rig, observations, LossWeights(),
                                         kPoseTerms);
  };
  EnergyPool pool(factory, 3);
  EXPECT_EQ(pool.NumThreads(), 3);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Eigen::Vector3d forward = rig.cameras[0].cam_from_world.rotation.row(2).transpose();
  const Eigen::Vector3d behind = rig.cameras[0].CenterInWorld() - 1000.0 * forward - centre;
  std::vector<EnergySample> samples(5);
  for (EnergySample& s : samples) {
    s.observations = &observations;
    s.dofs = scene->pose.data();
    s.translation = zero.data();
  }
  samples[2].translation = behind.data();
  FrameEnergy single =
      FrameEnergy(character, nullptr, rig, observations, LossWeights(), kPoseTerms);
  single.parameters().dofs() = scene->pose;
  Eigen::VectorXd gradient;
  const double expected = single.Evaluate(kPoseGroups, &gradient);
  for (int batch = 0; batch < 3; ++batch) {
    BatchEvaluation out;
    pool.Evaluate(samples, kPoseGroups, &out);
    EXPECT_FALSE(out.ok());
    ASSERT_EQ(out.errors.size(), 5u);
    EXPECT_NE(out.errors[2].find("behind a camera"), std::string::npos) << out.errors[2];
    EXPECT_EQ(out.costs[2], 0.0);
    EXPECT_EQ(out.gradients.row(2).norm(), 0.0);
    for (int s : {0, 1, 3, 4}) {
      EXPECT_TRUE(out.errors[s].empty()) << out.errors[s];
      EXPECT_EQ(out.costs[s], expected);
      EXPECT_EQ((out.gradients.row(s) - gradient.transpose()).norm(), 0.0);
      EXPECT_EQ(out.term_costs.row(s).sum(), expected);
    }
  }
  EXPECT_THROW(EnergyPool(factory, 0), Error);
}

}  // namespace
}  // namespace deepcap
