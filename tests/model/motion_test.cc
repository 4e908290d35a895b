#include "model/motion.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

Motion TwoFrames() {
  Motion m;
  m.frame_ids = {7, 8};
  m.frames = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(3, 6, -1)};
  return m;
}

TEST(MeanDofs, AveragesEachDof) {
  EXPECT_TRUE(MeanDofs(TwoFrames()).isApprox(Eigen::Vector3d(2, 4, 1)));
  EXPECT_EQ(MeanDofs(Motion()).size(), 0);
}

TEST(WithMeanPose, KeepsOnlyTheNamedDofs) {
  const Motion m = WithMeanPose(TwoFrames(), Eigen::Vector3d(10, 20, 30), {0});
  EXPECT_EQ(m.frame_ids, (std::vector<int>{7, 8}));
  EXPECT_TRUE(m.frames[0].isApprox(Eigen::Vector3d(1, 20, 30)));
  EXPECT_TRUE(m.frames[1].isApprox(Eigen::Vector3d(3, 20, 30)));
  EXPECT_THROW(WithMeanPose(TwoFrames(), Eigen::Vector2d(1, 2), {}), Error);
}

}  // namespace
}  // namespace deepcap
