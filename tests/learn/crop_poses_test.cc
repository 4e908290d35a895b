// Which fold poses each frame for cross-fitted DefNet training, and the perturbed poses of
// --pose_perturbation (learn/crop_poses.h).
#include "learn/crop_poses.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

TEST(HeldOutFoldOfFrames, PicksTheFirstFoldThatDidNotTrainOnTheFrame) {
  // Two folds of alternating blocks, and a third that trained on everything but frame 5.
  const std::vector<std::vector<int>> trained = {{0, 1, 4, 5}, {2, 3, 4, 5}, {0, 1, 2, 3, 4}};
  EXPECT_EQ(HeldOutFoldOfFrames({0, 1, 2, 3, 5}, trained, "--pose_folds"),
            (std::vector<int>{1, 1, 0, 0, 2}));
  EXPECT_EQ(HeldOutFoldOfFrames({}, trained, "--pose_folds"), std::vector<int>{});
}

TEST(HeldOutFoldOfFrames, RefusesAFrameEveryFoldTrainedOn) {
  try {
    HeldOutFoldOfFrames({0, 4}, {{0, 4}, {4}}, "--pose_folds");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "--pose_folds: every fold trained on frame 4; expected folds that each leave out "
              "some frames, every frame by one");
  }
}

TEST(PerturbedDofs, AddsTheNoiseToTheRegressedDofsWithinTheirLimits) {
  Skeleton skeleton;
  skeleton.dofs.resize(4);
  skeleton.dofs[1].has_limits = true;
  skeleton.dofs[1].lower = -0.5;
  skeleton.dofs[1].upper = 0.5;
  const Eigen::Vector4d dofs(1.0, 0.4, -0.2, 3.0);
  const Eigen::VectorXd out = PerturbedDofs(skeleton, dofs, {1, 2}, {0.3, -0.1});
  EXPECT_EQ(out[0], 1.0);  // not regressed
  EXPECT_EQ(out[1], 0.5);  // 0.7 clamped to the upper limit
  EXPECT_DOUBLE_EQ(out[2], -0.3);
  EXPECT_EQ(out[3], 3.0);
  EXPECT_THROW(PerturbedDofs(skeleton, dofs, {1, 2}, {0.3}), Error);
}

}  // namespace
}  // namespace deepcap
