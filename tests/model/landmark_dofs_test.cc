#include "model/landmark_dofs.h"

#include <gtest/gtest.h>

#include "io/character_io.h"
#include "test_data.h"

namespace deepcap {
namespace {

Joint MakeJoint(const char* name, int parent, const Eigen::Vector3d& offset,
                const Eigen::Vector3d& axis, JointType type = JointType::kRevolute) {
  Joint joint;
  joint.name = name;
  joint.parent = parent;
  joint.offset = offset;
  joint.axis = axis;
  joint.type = type;
  return joint;
}

// root (prismatic x) -> shoulder (z) -> roll (x, about the upper arm) -> elbow (z, 100 mm along
// x) -> wrist (z, 100 mm further) -> finger (z, 30 mm further). The landmark sits at the wrist.
Skeleton Arm() {
  Skeleton s;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), z = Eigen::Vector3d::UnitZ();
  s.joints = {MakeJoint("root", -1, Eigen::Vector3d::Zero(), x, JointType::kPrismatic),
              MakeJoint("shoulder", 0, Eigen::Vector3d::Zero(), z),
              MakeJoint("roll", 1, Eigen::Vector3d::Zero(), x),
              MakeJoint("elbow", 2, 100 * x, z),
              MakeJoint("wrist", 3, 100 * x, z),
              MakeJoint("finger", 4, 30 * x, z)};
  for (int j = 0; j < 6; ++j) s.dofs.push_back({s.joints[j].name, false, 0, 0, {{j, 1.0}}});
  s.dofs[3].has_limits = true;  // the elbow bends one way only
  s.dofs[3].lower = -2.0;
  s.dofs[3].upper = 0.0;
  s.Finalize();
  return s;
}

TEST(DofsMovingLandmarks, ALandmarkAtAJointSeesNeitherItsRotationNorATwistThroughIt) {
  const Skeleton arm = Arm();
  LandmarkSet wrist;
  wrist.landmarks.push_back({"wrist", 4});
  // The roll moves the wrist only with the elbow bent, which the rest pose would not show.
  EXPECT_EQ(DofsMovingLandmarks(arm, wrist),
            (std::vector<bool>{true, true, true, true, false, false}));
  // Offset from its joint, a landmark sees that joint's rotation too.
  wrist.landmarks[0].offset = Eigen::Vector3d(10, 0, 0);
  EXPECT_EQ(DofsMovingLandmarks(arm, wrist),
            (std::vector<bool>{true, true, true, true, true, false}));
  EXPECT_EQ(DofsMovingLandmarks(arm, LandmarkSet()), std::vector<bool>(6, false));
}

TEST(DofsMovingLandmarks, DdcWristsAndFingersAreUnobservedArmsAreObserved) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const Character ddc = LoadCharacter(testing::DdcPath("ddc.character"));
  const std::vector<bool> moves = DofsMovingLandmarks(ddc.skeleton, ddc.landmarks);
  auto moved = [&](const std::string& name) {
    for (int d = 0; d < ddc.skeleton.NumDofs(); ++d)
      if (ddc.skeleton.dofs[d].name == name) return static_cast<bool>(moves[d]);
    ADD_FAILURE() << "no DOF " << name;
    return false;
  };
  for (const char* name : {"left_forearm_twist", "left_hand_y", "left_hand_z", "right_hand_z",
                           "left_index_flex1", "right_thumb_z"})
    EXPECT_FALSE(moved(name)) << name;
  for (const char* name : {"left_shoulder_twist", "left_elbow", "right_elbow", "spine_twist",
                           "head_twist", "rotate_y"})
    EXPECT_TRUE(moved(name)) << name;
}

}  // namespace
}  // namespace deepcap
