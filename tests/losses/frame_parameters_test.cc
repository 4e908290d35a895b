#include "losses/frame_parameters.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

TEST(FrameParameters, GroupsLieInStorageOrder) {
  FrameParameters p(5, 2);  // 5 DOFs, t, 2 nodes: 5 + 3 + 6 + 6 values
  EXPECT_EQ(p.GroupsSize(kAllGroups), 20);
  EXPECT_EQ(p.GroupsSize(kDeformationGroups), 12);
  EXPECT_EQ(p.translation_block(), p.dofs_block() + 5);
  EXPECT_EQ(p.euler_block(1), p.dofs_block() + 8 + 3);
  EXPECT_EQ(p.node_translation_block(0), p.dofs_block() + 14);
  // Offsets within a gradient over some groups.
  EXPECT_EQ(p.GroupOffset(kAllGroups, kNodeTranslationGroup), 14);
  EXPECT_EQ(p.GroupOffset(kDeformationGroups, kNodeEulerGroup), 0);
  EXPECT_EQ(p.GroupOffset(kDeformationGroups, kNodeTranslationGroup), 6);
  EXPECT_EQ(p.GroupOffset(kDofsGroup | kNodeTranslationGroup, kNodeTranslationGroup), 5);
  EXPECT_EQ(p.GroupOffset(kDofsGroup, kTranslationGroup), -1);
}

TEST(FrameParameters, LocateFindsTheGroupAndIndex) {
  FrameParameters p(4, 3);
  ParameterGroup group;
  int index = -1;
  ASSERT_TRUE(p.Locate(p.dofs_block() + 3, &group, &index));
  EXPECT_EQ(group, kDofsGroup);
  EXPECT_EQ(index, 3);
  ASSERT_TRUE(p.Locate(p.translation_block() + 2, &group, &index));
  EXPECT_EQ(group, kTranslationGroup);
  EXPECT_EQ(index, 2);
  ASSERT_TRUE(p.Locate(p.euler_block(2), &group, &index));
  EXPECT_EQ(group, kNodeEulerGroup);
  EXPECT_EQ(index, 6);
  ASSERT_TRUE(p.Locate(p.node_translation_block(1) + 1, &group, &index));
  EXPECT_EQ(group, kNodeTranslationGroup);
  EXPECT_EQ(index, 4);
  double elsewhere = 0;
  EXPECT_FALSE(p.Locate(&elsewhere, &group, &index));
  EXPECT_FALSE(p.Locate(p.node_translation_block(2) + 3, &group, &index));  // one past the end
}

TEST(FrameParameters, WritesAreSizeCheckedAndZeroInitialised) {
  FrameParameters p(3, 2);
  EXPECT_EQ(p.node_euler().norm() + p.node_translation().norm() + p.translation().norm(), 0.0);
  const double* storage = p.dofs_block();
  p.SetDofs(Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(p.dofs()[2], 3.0);
  EXPECT_THROW(p.SetDofs(Eigen::VectorXd::Ones(4)), Error);
  p.SetDeformation({1, 2, 3, 4, 5, 6}, {});
  EXPECT_EQ(p.NodeEulerVector(), std::vector<double>({1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(p.NodeTranslationVector(), std::vector<double>(6, 0.0));
  EXPECT_THROW(p.SetDeformation({1, 2}, {}), Error);
  p.SetDeformation({}, {});
  EXPECT_EQ(p.node_euler().norm(), 0.0);
  EXPECT_EQ(p.dofs_block(), storage);  // writes never move the storage
}

}  // namespace
}  // namespace deepcap
