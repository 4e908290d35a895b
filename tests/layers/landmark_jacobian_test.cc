#include "layers/landmark_jacobian.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "core/error.h"
#include "io/character_io.h"
#include "model/kinematics.h"
#include "test_data.h"

namespace deepcap {
namespace {

constexpr int kJetSize = 16;
using Jet = ceres::Jet<double, kJetSize>;

// The landmark Jacobian by forward-mode automatic differentiation, kJetSize DOFs at a time.
Eigen::MatrixXd JetJacobian(const Skeleton& skeleton, const LandmarkSet& landmarks,
                            const Eigen::VectorXd& dofs) {
  const int num_dofs = skeleton.NumDofs();
  Eigen::MatrixXd jacobian(3 * landmarks.Size(), num_dofs);
  std::vector<Jet> jet_dofs(num_dofs);
  std::vector<RigidTransform<Jet>> world_from_joint;
  std::vector<Vector3<Jet>> positions;
  for (int first = 0; first < num_dofs; first += kJetSize) {
    for (int d = 0; d < num_dofs; ++d) {
      jet_dofs[d] = Jet(dofs[d]);
      if (d >= first && d < first + kJetSize) jet_dofs[d].v[d - first] = 1.0;
    }
    ComputeWorldFromJoint(skeleton, jet_dofs.data(), &world_from_joint);
    LandmarkPositions(skeleton, landmarks, world_from_joint, &positions);
    for (int m = 0; m < landmarks.Size(); ++m) {
      for (int k = 0; k < 3; ++k) {
        for (int d = first; d < std::min(num_dofs, first + kJetSize); ++d) {
          jacobian(3 * m + k, d) = positions[m][k].v[d - first];
        }
      }
    }
  }
  return jacobian;
}

Eigen::MatrixXd AnalyticJacobian(const LandmarkJacobian& jacobian, const Skeleton& skeleton,
                                 const LandmarkSet& landmarks, const Eigen::VectorXd& dofs,
                                 Eigen::MatrixXd* reused) {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(skeleton, dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d> positions;
  LandmarkPositions(skeleton, landmarks, world_from_joint, &positions);
  jacobian.Compute(world_from_joint, positions, reused);
  return *reused;
}

TEST(LandmarkJacobian, MatchesJetsOnDdcAtRandomPoses) {
  const std::string path = testing::DdcPath("ddc.character");
  DEEPCAP_REQUIRE_FILE(path);
  const Character character = LoadCharacter(path);
  ASSERT_EQ(character.landmarks.Size(), kNumDeepCapLandmarks);
  const LandmarkJacobian jacobian(character.skeleton, character.landmarks);
  EXPECT_EQ(jacobian.NumDofs(), character.skeleton.NumDofs());
  std::mt19937 rng(20200614);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd reused;  // zeroed once, then only the pattern is written
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd dofs = character.rest_dofs;
    for (int d = 0; d < dofs.size(); ++d) dofs[d] += uniform(rng);
    const Eigen::MatrixXd expected = JetJacobian(character.skeleton, character.landmarks, dofs);
    const Eigen::MatrixXd actual =
        AnalyticJacobian(jacobian, character.skeleton, character.landmarks, dofs, &reused);
    const double scale = std::max(1.0, expected.cwiseAbs().maxCoeff());
    const double difference = (actual - expected).cwiseAbs().maxCoeff();
    EXPECT_LE(difference, 1e-8 * scale) << "trial " << trial;
    worst = std::max(worst, difference / scale);
  }
  std::ostringstream worst_text;
  worst_text << std::scientific << worst;
  RecordProperty("max_relative_difference", worst_text.str());
  // The root translation (weight 1000: metres to mm) moves every landmark alike; the root
  // rotation does not.
  const int tx = character.skeleton.FindDof("translate_x");
  const int ry = character.skeleton.FindDof("rotate_y");
  ASSERT_GE(tx, 0);
  ASSERT_GE(ry, 0);
  EXPECT_TRUE(jacobian.uniform_dofs()[tx]);
  EXPECT_FALSE(jacobian.uniform_dofs()[ry]);
  EXPECT_NEAR(reused(0, tx), 1000.0, 1e-9);
}

// A chain with fixed orientations, a prismatic joint below a revolute one and a DOF that drives
// several joints with different weights, so every branch of the formula is exercised.
TEST(LandmarkJacobian, MatchesJetsOnOrientedChainWithSharedDofs) {
  Skeleton s;
  const auto joint = [](const std::string& name, JointType type, int parent,
                        const Eigen::Vector3d& offset, const Eigen::Vector3d& axis) {
    Joint j;
    j.name = name;
    j.type = type;
    j.parent = parent;
    j.offset = offset;
    j.axis = axis.normalized();
    return j;
  };
  s.joints.push_back(joint("root", JointType::kPrismatic, -1, {0, 0, 0}, {0, 0, 1}));
  s.joints.push_back(joint("hip", JointType::kRevolute, 0, {10, 20, 0}, {1, 1, 0}));
  s.joints.push_back(joint("slide", JointType::kPrismatic, 1, {0, 50, 5}, {0, 1, 1}));
  s.joints.push_back(joint("knee", JointType::kRevolute, 2, {0, 80, 0}, {0, 0, 1}));
  s.joints.push_back(joint("side", JointType::kRevolute, 1, {30, 0, 0}, {0, 1, 0}));
  s.joints[2].orientation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  s.joints[3].orientation = Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitX()).matrix();
  s.joints[3].scale = 1.3;
  s.dofs.push_back({"t", false, 0, 0, {{0, 1000.0}}});
  s.dofs.push_back({"bend", false, 0, 0, {{1, 1.0}, {3, 0.5}, {4, -0.3}}});
  s.dofs.push_back({"slide", false, 0, 0, {{2, 20.0}}});
  s.dofs.push_back({"unused", false, 0, 0, {}});
  s.Finalize();
  LandmarkSet landmarks;
  landmarks.landmarks.push_back({"foot", 3, -1, Eigen::Vector3d(5, 40, -3), -1, false});
  landmarks.landmarks.push_back({"hand", 4, -1, Eigen::Vector3d(0, 0, 25), -1, false});
  landmarks.landmarks.push_back({"hip", 1, -1, Eigen::Vector3d::Zero(), -1, false});
  const LandmarkJacobian jacobian(s, landmarks);
  // foot: t, bend, slide; hand: t, bend; hip: t, bend.
  EXPECT_EQ(jacobian.NumEntries(), 3 + 2 + 2);
  EXPECT_TRUE(jacobian.uniform_dofs()[0]);
  EXPECT_FALSE(jacobian.uniform_dofs()[1]);
  EXPECT_FALSE(jacobian.uniform_dofs()[2]);  // "slide" does not move the hand
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.5, 1.5);
  Eigen::MatrixXd reused;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd dofs(4);
    for (int d = 0; d < 4; ++d) dofs[d] = uniform(rng);
    const Eigen::MatrixXd expected = JetJacobian(s, landmarks, dofs);
    const Eigen::MatrixXd actual = AnalyticJacobian(jacobian, s, landmarks, dofs, &reused);
    EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(),
              1e-8 * std::max(1.0, expected.cwiseAbs().maxCoeff()));
  }
}

TEST(LandmarkJacobian, RejectsLandmarkOnMissingJoint) {
  Skeleton s;
  s.joints.resize(1);
  s.Finalize();
  LandmarkSet landmarks;
  landmarks.landmarks.push_back({"nose", 3, -1, Eigen::Vector3d::Zero(), -1, false});
  try {
    LandmarkJacobian jacobian(s, landmarks);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'nose'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace deepcap
