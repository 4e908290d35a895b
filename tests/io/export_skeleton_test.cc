#include "io/export_skeleton.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "export_test_data.h"
#include "io/character_io.h"
#include "model/kinematics.h"
#include "test_data.h"

namespace deepcap {
namespace {

using testing::ExportTestCharacter;
using testing::ExportTestMotion;
using ::testing::HasSubstr;

std::vector<std::string> Names(const ExportSkeleton& s) {
  std::vector<std::string> names;
  for (const ExportJoint& j : s.joints()) names.push_back(j.name);
  return names;
}

std::string ParentName(const ExportSkeleton& s, const std::string& name) {
  for (const ExportJoint& j : s.joints())
    if (j.name == name) return j.parent < 0 ? "" : s.joints()[j.parent].name;
  return "(absent)";
}

TEST(ExportSkeleton, ChainsAtOnePlaceBecomeOneJointNamedAfterTheirPivot) {
  const Character c = ExportTestCharacter();
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  // larm_rz is bound by the skin, so the left arm's chain ends there and goes on in larm_ry, the
  // pivot of larm_ry -> larm_scale (a bone-length joint after the rotation).
  EXPECT_EQ(Names(s),
            (std::vector<std::string>{"root_rx", "spine_rz", "neck_rx", "head_ee", "larm_rz",
                                      "larm_ry", "lfore_rx", "lhand_ee", "rarm_rz", "rhand_ee",
                                      "lleg_rx", "lknee_rx", "lfoot_ee"}));
  EXPECT_EQ(ParentName(s, "root_rx"), "");
  EXPECT_EQ(ParentName(s, "spine_rz"), "root_rx");
  EXPECT_EQ(ParentName(s, "larm_rz"), "spine_rz");
  EXPECT_EQ(ParentName(s, "larm_ry"), "larm_rz");
  EXPECT_EQ(ParentName(s, "lfore_rx"), "larm_ry");
  EXPECT_EQ(ParentName(s, "lleg_rx"), "root_rx");
  EXPECT_EQ(s.Roots(), std::vector<int>{0});
  EXPECT_EQ(s.ExportJointOf(c.skeleton.FindJoint("root_ty")), -1);
  EXPECT_EQ(s.ExportJointOf(c.skeleton.FindJoint("larm_scale")), -1);
  EXPECT_EQ(s.ExportJointOf(c.skeleton.FindJoint("larm_ry")), 5);
  EXPECT_EQ(s.ChainOf(c.skeleton.FindJoint("larm_scale")), 5);
  EXPECT_EQ(s.ChainOf(c.skeleton.FindJoint("root_ty")), 0);
  EXPECT_EQ(s.ExportJointOf(-1), -1);
  EXPECT_EQ(s.ChainOf(c.skeleton.NumJoints()), -1);
  for (int bone_joint : c.skin.bone_joint) EXPECT_GE(s.ChainOf(bone_joint), 0);

  // Without a skin nothing splits the arm's chain.
  const ExportSkeleton unskinned(c.skeleton, Skin(), c.rest_dofs);
  EXPECT_EQ(unskinned.NumJoints(), 12);
  EXPECT_EQ(ParentName(unskinned, "lfore_rx"), "larm_ry");
  EXPECT_EQ(ParentName(unskinned, "larm_ry"), "spine_rz");
}

TEST(ExportSkeleton, PosesAreRotationsFromRestAndJointPositions) {
  const Character c = ExportTestCharacter();
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(c.skeleton, c.rest_dofs.data(), &world_from_joint);
  const std::vector<RigidTransformd> rest = s.Pose(world_from_joint);
  for (int j = 0; j < s.NumJoints(); ++j) {
    EXPECT_LT((rest[j].rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12) << j;
    EXPECT_EQ(rest[j].translation, world_from_joint[s.joints()[j].joint].translation) << j;
    EXPECT_EQ(s.rest()[j].translation, rest[j].translation) << j;
    EXPECT_EQ(s.rest()[j].rotation, Eigen::Matrix3d::Identity()) << j;
  }
  // In every frame a joint is its parent's transform times the rest offset turned by the local
  // rotation: what a BVH or glTF reader composes.
  const Motion motion = ExportTestMotion(c, 6);
  for (const Eigen::VectorXd& dofs : motion.frames) {
    ComputeWorldFromJoint(c.skeleton, dofs.data(), &world_from_joint);
    const std::vector<RigidTransformd> pose = s.Pose(world_from_joint);
    std::vector<RigidTransformd> composed(s.NumJoints());
    for (int j = 0; j < s.NumJoints(); ++j) {
      const int parent = s.joints()[j].parent;
      RigidTransformd local = s.Local(pose, j);
      if (parent >= 0) local.translation = s.Local(s.rest(), j).translation;
      composed[j] = parent < 0 ? local : composed[parent] * local;
      EXPECT_LT(
          (composed[j].translation - world_from_joint[s.joints()[j].joint].translation).norm(),
          1e-9)
          << s.joints()[j].name;
      EXPECT_LT((composed[j].rotation - pose[j].rotation).norm(), 1e-12) << j;
    }
  }
}

TEST(ExportSkeleton, RejectsARestPoseOfAnotherSize) {
  const Character c = ExportTestCharacter();
  try {
    ExportSkeleton(c.skeleton, c.skin, Eigen::VectorXd::Zero(3));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected 15 rest DOFs, found 3"));
  }
}

TEST(ExportSkeleton, DdcHas73JointsOneRootAndEverySkinBone) {
  const std::string path = testing::DdcPath("ddc.character");
  DEEPCAP_REQUIRE_FILE(path);
  const Character c = LoadCharacter(path);
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  EXPECT_EQ(s.NumJoints(), 73);
  ASSERT_EQ(s.Roots().size(), 1u);
  EXPECT_EQ(s.joints()[s.Roots()[0]].name, "Root_rx");
  EXPECT_EQ(ParentName(s, "Spine3_rx"), "Root_rx");
  EXPECT_EQ(ParentName(s, "LeftLeg_rz"),
            "LeftUpLeg_ry");  // LeftLegScale is in LeftUpLeg_ry's chain
  EXPECT_EQ(ParentName(s, "LeftForeArmRoll"), "LeftForeArm_rz");  // a second pivot
  for (int bone_joint : c.skin.bone_joint) EXPECT_GE(s.ChainOf(bone_joint), 0);
}

}  // namespace
}  // namespace deepcap
