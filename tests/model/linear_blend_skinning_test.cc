#include "model/linear_blend_skinning.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

// Two joints: 0 at the origin, 1 at (1, 0, 0). The pose moves joint 0 up by 5 and turns joint 1
// by 90 degrees about z (about its own position).
class LinearBlendSkinningTest : public ::testing::Test {
 protected:
  void SetUp() override {
    skin_.bone_names = {"a", "b"};
    skin_.bone_joint = {0, 1};
    skin_.AddVertex({{1, 0.5}, {0, 0.5}});  // (2, 0, 0), half each
    skin_.AddVertex({{1, 1.0}});            // (1, 0, 0), on joint 1's pivot
    skin_.AddVertex({{0, 1.0}});            // (0, 1, 0), rigid with joint 0
    skin_.AddVertex({});                    // (3, 3, 3), no influence
    rest_vertices_ = {{2, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 3, 3}};
    rest_ = {RigidTransformd(),
             RigidTransformd(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 0))};
    pose_ = {RigidTransformd(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 5)),
             RigidTransformd(RotationZ(M_PI / 2), Eigen::Vector3d(1, 0, 0))};
  }
  Skin skin_;
  std::vector<Eigen::Vector3d> rest_vertices_;
  std::vector<RigidTransformd> rest_, pose_;
};

TEST_F(LinearBlendSkinningTest, MatchesHandComputedPositions) {
  std::vector<Eigen::Vector3d> posed;
  LinearBlendSkinning(skin_, pose_, rest_, rest_vertices_, &posed);
  ASSERT_EQ(posed.size(), 4u);
  // Bone a takes (2,0,0) to (2,0,5); bone b to (1,1,0); the blend is their mean.
  EXPECT_TRUE(posed[0].isApprox(Eigen::Vector3d(1.5, 0.5, 2.5), 1e-12)) << posed[0].transpose();
  EXPECT_TRUE(posed[1].isApprox(Eigen::Vector3d(1, 0, 0), 1e-12)) << posed[1].transpose();
  EXPECT_TRUE(posed[2].isApprox(Eigen::Vector3d(0, 1, 5), 1e-12)) << posed[2].transpose();
  EXPECT_EQ(posed[3], Eigen::Vector3d(3, 3, 3));
}

TEST_F(LinearBlendSkinningTest, RestPoseLeavesVerticesInPlace) {
  std::vector<Eigen::Vector3d> posed;
  LinearBlendSkinning(skin_, rest_, rest_, rest_vertices_, &posed);
  for (size_t i = 0; i < posed.size(); ++i)
    EXPECT_TRUE(posed[i].isApprox(rest_vertices_[i], 1e-15));
}

TEST_F(LinearBlendSkinningTest, RejectsMismatchedInputs) {
  std::vector<Eigen::Vector3d> posed;
  rest_vertices_.pop_back();
  EXPECT_THROW(LinearBlendSkinning(skin_, pose_, rest_, rest_vertices_, &posed), Error);
  rest_vertices_.push_back({3, 3, 3});
  pose_.pop_back();
  EXPECT_THROW(LinearBlendSkinning(skin_, pose_, rest_, rest_vertices_, &posed), Error);
  rest_.pop_back();
  EXPECT_THROW(LinearBlendSkinning(skin_, pose_, rest_, rest_vertices_, &posed),
               Error);  // no joint 1
}

}  // namespace
}  // namespace deepcap
