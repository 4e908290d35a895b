#include "model/kinematics.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "io/skeletool_motion.h"
#include "io/skeletool_skeleton.h"
#include "test_data.h"

namespace deepcap {
namespace {

// root (prismatic x, weight 1000) -> elbow (revolute z at +100 x) -> hand (at +50 x).
Skeleton TwoLinkArm() {
  Skeleton s;
  Joint root;
  root.name = "root_tx";
  root.type = JointType::kPrismatic;
  root.axis = Eigen::Vector3d::UnitX();
  Joint elbow;
  elbow.name = "elbow";
  elbow.parent = 0;
  elbow.offset = Eigen::Vector3d(100, 0, 0);
  elbow.axis = Eigen::Vector3d::UnitZ();
  Joint hand;
  hand.name = "hand";
  hand.parent = 1;
  hand.offset = Eigen::Vector3d(25, 0, 0);
  hand.scale = 2.0;  // translation = offset * scale = 50
  hand.axis = Eigen::Vector3d::UnitZ();
  s.joints = {root, elbow, hand};
  Dof tx{"tx", false, 0, 0, {{0, 1000.0}}};
  // One DOF spread over two joints with different weights.
  Dof bend{"bend", true, -1, 1, {{1, 1.0}, {2, 0.5}}};
  s.dofs = {tx, bend};
  Marker tip;
  tip.name = "tip";
  tip.joint = 2;
  tip.offset = Eigen::Vector3d(10, 0, 0);
  s.markers = {tip};
  s.Finalize();
  return s;
}

TEST(Kinematics, HandComputedTwoLinkArm) {
  const Skeleton s = TwoLinkArm();
  const double dofs[2] = {0.002, M_PI / 2};  // 2 mm along x; elbow 90 deg, hand 45 deg more
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(s, dofs, &world_from_joint);
  EXPECT_LT((world_from_joint[0].translation - Eigen::Vector3d(2, 0, 0)).norm(), 1e-12);
  EXPECT_LT((world_from_joint[1].translation - Eigen::Vector3d(102, 0, 0)).norm(), 1e-12);
  // The hand sits 50 mm along the elbow's rotated x axis, i.e. along +y.
  EXPECT_LT((world_from_joint[2].translation - Eigen::Vector3d(102, 50, 0)).norm(), 1e-12);
  std::vector<Eigen::Vector3d> markers;
  MarkerPositions(s, world_from_joint, &markers);
  // Total rotation 135 deg: the marker's +x offset points to (-sqrt(.5), sqrt(.5)).
  EXPECT_LT(
      (markers[0] - Eigen::Vector3d(102 - 10 * std::sqrt(0.5), 50 + 10 * std::sqrt(0.5), 0)).norm(),
      1e-12);
  double params[3];
  ComputeJointParameters(s, dofs, params);
  EXPECT_DOUBLE_EQ(params[0], 2.0);
  EXPECT_DOUBLE_EQ(params[2], M_PI / 4);
}

TEST(Kinematics, OrientationIsAppliedBeforeTheJointMotion) {
  Skeleton s;
  Joint j;
  j.name = "j";
  j.offset = Eigen::Vector3d(0, 10, 0);
  j.orientation = RotationZ(M_PI / 2);
  j.type = JointType::kPrismatic;
  j.axis = Eigen::Vector3d::UnitX();
  s.joints = {j};
  s.dofs = {Dof{"d", false, 0, 0, {{0, 1.0}}}};
  s.Finalize();
  const double dof = 3.0;
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(s, &dof, &world_from_joint);
  // The joint's x axis is the world's y axis after the fixed orientation.
  EXPECT_LT((world_from_joint[0].translation - Eigen::Vector3d(0, 13, 0)).norm(), 1e-12);
}

TEST(Kinematics, JetDerivativesMatchFiniteDifferences) {
  const std::string path = testing::DdcPath("ddc.skeleton");
  DEEPCAP_REQUIRE_FILE(path);
  const Skeleton s = ReadSkeletoolSkeleton(path);
  using Jet = ceres::Jet<double, 4>;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::uniform_int_distribution<int> pick(0, s.NumDofs() - 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> dofs(s.NumDofs());
    for (double& d : dofs) d = u(rng);
    int chosen[4];
    for (int& c : chosen) c = pick(rng);
    std::vector<Jet> jets(dofs.begin(), dofs.end());
    for (int k = 0; k < 4; ++k) jets[chosen[k]].v[k] += 1.0;  // repeated picks add up, as FD does
    std::vector<RigidTransform<Jet>> jet_transforms;
    ComputeWorldFromJoint(s, jets.data(), &jet_transforms);
    for (int k = 0; k < 4; ++k) {
      const double h = 1e-6;
      std::vector<double> plus = dofs, minus = dofs;
      plus[chosen[k]] += h;
      minus[chosen[k]] -= h;
      std::vector<RigidTransformd> tp, tm;
      ComputeWorldFromJoint(s, plus.data(), &tp);
      ComputeWorldFromJoint(s, minus.data(), &tm);
      for (int j = 0; j < s.NumJoints(); ++j) {
        const Eigen::Vector3d fd = (tp[j].translation - tm[j].translation) / (2 * h);
        // Count how often this DOF was picked, as the Jet seeds sum.
        int times = 0;
        for (int c : chosen) times += c == chosen[k];
        double tolerance = 1e-4 * std::max(1.0, fd.norm());
        for (int a = 0; a < 3; ++a) {
          double jet_derivative = 0;
          for (int m = 0; m < 4; ++m)
            if (chosen[m] == chosen[k]) jet_derivative += jet_transforms[j].translation[a].v[m];
          EXPECT_NEAR(jet_derivative / times, fd[a], tolerance)
              << "joint " << j << " dof " << chosen[k];
        }
      }
    }
  }
}

TEST(Kinematics, DdcRestPoseFeetAndHead) {
  const std::string path = testing::DdcPath("ddc.skeleton");
  DEEPCAP_REQUIRE_FILE(path);
  const Skeleton s = ReadSkeletoolSkeleton(path);
  const Motion rest = ReadSkeletoolMotion(testing::DdcPath("ddc.motion"), s.NumDofs());
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(s, rest.frames[0].data(), &world_from_joint);
  const double head = world_from_joint[s.FindJoint("HeadEE")].translation.y();
  EXPECT_NEAR(head, 1744.0, 10.0);
  for (const char* foot : {"LeftFootEE", "RightFootEE"}) {
    const double y = world_from_joint[s.FindJoint(foot)].translation.y();
    EXPECT_GT(y, 0.0) << foot;
    EXPECT_LT(y, 30.0) << foot;
  }
}

TEST(Kinematics, DdcBoneLengthsStayConstantOverTheCapturedMotion) {
  const std::string path = testing::DdcPath("ddc.skeleton");
  const std::string motion_path = testing::DdcPath("skeletoolToGTPose/poseAngles.motion");
  DEEPCAP_REQUIRE_FILE(motion_path);
  const Skeleton s = ReadSkeletoolSkeleton(path);
  const Motion motion = ReadSkeletoolMotion(motion_path, s.NumDofs());
  ASSERT_EQ(motion.NumFrames(), 1000);
  std::vector<RigidTransformd> world_from_joint;
  std::vector<double> first;
  double worst = 0;
  for (int f = 0; f < motion.NumFrames(); f += 7) {
    ComputeWorldFromJoint(s, motion.frames[f].data(), &world_from_joint);
    std::vector<double> lengths;
    for (int j = 1; j < s.NumJoints(); ++j) {
      // The root's prismatic chain is the global translation, not a bone.
      if (s.joints[j].name.rfind("Root_", 0) == 0) continue;
      const int p = s.joints[j].parent;
      lengths.push_back((world_from_joint[j].translation - world_from_joint[p].translation).norm());
    }
    if (first.empty()) first = lengths;
    for (size_t k = 0; k < lengths.size(); ++k)
      worst = std::max(worst, std::abs(lengths[k] - first[k]));
  }
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace deepcap
