#include "io/bvh_writer.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "export_test_data.h"
#include "io/assimp_character.h"
#include "io/bvh.h"
#include "io/character_io.h"
#include "io/skeletool_motion.h"
#include "model/kinematics.h"
#include "test_data.h"

namespace deepcap {
namespace {

using testing::ExportTestCharacter;
using testing::ExportTestMotion;
using ::testing::HasSubstr;
using testing::Poses;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Reads `path` back with the project's BVH reader and returns the largest distance (mm) between
// a BVH joint's world position and the export joint's of the same name, and the largest angle
// between their world rotations, over all frames.
void CompareWithReadBvh(const std::string& path, double mm_per_unit, const ExportSkeleton& s,
                        const std::vector<std::vector<RigidTransformd>>& poses, double* max_mm,
                        double* max_rad) {
  const Bvh bvh = ReadBvh(path, {mm_per_unit});
  ASSERT_EQ(bvh.motion.NumFrames(), static_cast<int>(poses.size()));
  std::vector<int> last_of(s.NumJoints(), -1);
  for (size_t i = 0; i < bvh.bvh_joint_names.size(); ++i)
    for (int j = 0; j < s.NumJoints(); ++j)
      if (bvh.bvh_joint_names[i] == s.joints()[j].name) last_of[j] = bvh.bvh_joint_last[i];
  for (int j = 0; j < s.NumJoints(); ++j) ASSERT_GE(last_of[j], 0) << s.joints()[j].name;
  *max_mm = *max_rad = 0.0;
  std::vector<RigidTransformd> world_from_joint;
  for (size_t f = 0; f < poses.size(); ++f) {
    ComputeWorldFromJoint(bvh.skeleton, bvh.motion.frames[f].data(), &world_from_joint);
    for (int j = 0; j < s.NumJoints(); ++j) {
      const RigidTransformd& w = world_from_joint[last_of[j]];
      *max_mm = std::max(*max_mm, (w.translation - poses[f][j].translation).norm());
      *max_rad = std::max(*max_rad,
                          Eigen::AngleAxisd(w.rotation.transpose() * poses[f][j].rotation).angle());
    }
  }
}

TEST(BvhWriter, ReadsBackAsTheSameWorldJointsInEveryUnit) {
  const Character c = ExportTestCharacter();
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  const Motion motion = ExportTestMotion(c, 9);
  const auto poses = Poses(c, s, motion);
  const std::string dir = testing::TempDir("bvh_writer_units");
  for (double mm_per_unit : {1.0, 10.0, 1000.0}) {
    BvhWriteOptions options;
    options.mm_per_unit = mm_per_unit;
    options.frame_time_s = 1.0 / 15;
    const std::string path = dir + "/motion.bvh";
    const BvhWriteReport report = WriteBvh(path, s, poses, options);
    EXPECT_EQ(report.joints, 13);
    EXPECT_EQ(report.frames, 9);
    EXPECT_LT(report.max_offset_change_mm, 1e-9);
    double max_mm, max_rad;
    CompareWithReadBvh(path, mm_per_unit, s, poses, &max_mm, &max_rad);
    // Positions are written to 1e-4 mm, angles to 1e-6 degrees (1.7e-8 rad) per joint.
    EXPECT_LT(max_mm, 1e-3) << mm_per_unit;
    EXPECT_LT(max_rad, 1e-6) << mm_per_unit;
    const std::string text = ReadText(path);
    EXPECT_EQ(text.rfind("HIERARCHY\nROOT root_rx\n{\n  OFFSET 0", 0), 0u);
    EXPECT_THAT(text, HasSubstr("CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation "
                                "Xrotation\n"));
    EXPECT_THAT(text, HasSubstr("JOINT lfore_rx\n"));
    EXPECT_THAT(text, HasSubstr("Frames: 9\nFrame Time: 0.06666667\n"));
  }
  // The offset of the left forearm (250 mm along the turned arm) in each unit.
  BvhWriteOptions cm;
  cm.mm_per_unit = 10;
  WriteBvh(dir + "/cm.bvh", s, poses, cm);
  WriteBvh(dir + "/mm.bvh", s, poses);
  const Bvh in_cm = ReadBvh(dir + "/cm.bvh", {1.0}), in_mm = ReadBvh(dir + "/mm.bvh", {1.0});
  const int fore = in_mm.skeleton.FindJoint("lfore_rx");
  ASSERT_GE(fore, 0);
  EXPECT_NEAR(in_mm.skeleton.joints[fore].offset.norm(),
              10 * in_cm.skeleton.joints[fore].offset.norm(), 1e-3);
}

TEST(BvhWriter, AssimpReadsTheSameJointsAndKeys) {
  const Character c = ExportTestCharacter();
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  const Motion motion = ExportTestMotion(c, 5);
  const auto poses = Poses(c, s, motion);
  const std::string path = testing::TempDir("bvh_writer_assimp") + "/motion.bvh";
  WriteBvh(path, s, poses);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumAnimations, 1u);
  const aiAnimation* animation = scene->mAnimations[0];
  EXPECT_EQ(animation->mNumChannels, 13u);
  for (unsigned ch = 0; ch < animation->mNumChannels; ++ch) {
    EXPECT_EQ(animation->mChannels[ch]->mNumRotationKeys, 5u);
    // Only the root has position channels; assimp gives the others their offset as one key.
    const bool root = std::string(animation->mChannels[ch]->mNodeName.C_Str()) == "root_rx";
    EXPECT_EQ(animation->mChannels[ch]->mNumPositionKeys, root ? 5u : 1u);
  }
  // assimp keeps floats: 2e-7 relative, about 3e-4 mm at 1.5 m.
  double worst = 0.0;
  for (unsigned f = 0; f < 5; ++f) {
    const auto world = testing::AssimpNodeWorldAtKey(scene, f);
    for (int j = 0; j < s.NumJoints(); ++j) {
      const auto it = world.find(s.joints()[j].name);
      ASSERT_NE(it, world.end()) << s.joints()[j].name;
      const Eigen::Vector3d p = it->second.block<3, 1>(0, 3);
      worst = std::max(worst, (p - poses[f][j].translation).norm());
      EXPECT_LT((it->second.block<3, 3>(0, 0) - poses[f][j].rotation).norm(), 1e-5);
    }
  }
  EXPECT_LT(worst, 0.01);
}

TEST(BvhWriter, RefusesBonesThatChangeLength) {
  const Character c = ExportTestCharacter();
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  Motion motion = ExportTestMotion(c, 3);
  motion.frames[2][c.skeleton.FindDof("larm_scale")] += 0.005;  // 5 mm longer upper arm
  const std::string path = testing::TempDir("bvh_writer_lengths") + "/motion.bvh";
  try {
    WriteBvh(path, s, Poses(c, s, motion));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("motion.bvh: joint 'lfore_rx' moves 5.000 mm against its "
                                    "parent joint 'larm_ry' between frames 0 and 2"));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  try {
    WriteBvh(path, s, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected at least one frame"));
  }
}

TEST(BvhWriter, EulerAnglesAreContinuousAndExact) {
  // A turn about z by more than a full circle, with some tilt: no 360-degree jumps.
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 40; ++k) {
    const double z = 0.2 * k, y = 0.3 * std::sin(0.5 * k), x = 0.1 * k;
    const Eigen::Matrix3d r = RotationZ(z) * RotationY(y) * RotationX(x);
    const Eigen::Vector3d zyx = BvhEulerZYX(r, previous);
    EXPECT_LT((RotationZ(zyx[0]) * RotationY(zyx[1]) * RotationX(zyx[2]) - r).norm(), 1e-12);
    EXPECT_LT((zyx - previous).cwiseAbs().maxCoeff(), 0.25) << k;
    EXPECT_NEAR(zyx[0], z, 1e-9) << k;
    previous = zyx;
  }
  // Through the other solution: y past 90 degrees stays continuous.
  previous.setZero();
  for (int k = 0; k <= 30; ++k) {
    const double y = 0.1 * k;  // to 3 rad
    const Eigen::Vector3d zyx = BvhEulerZYX(RotationY(y), previous);
    EXPECT_LT((zyx - previous).cwiseAbs().maxCoeff(), 0.15) << k;
    previous = zyx;
  }
}

TEST(BvhWriter, DdcMotionRoundTripsThroughTheBvhReader) {
  const std::string character_path = testing::DdcPath("ddc.character");
  const std::string motion_path = testing::DdcPath("skeletoolToGTPose/poseAngles.motion");
  DEEPCAP_REQUIRE_FILE(character_path);
  DEEPCAP_REQUIRE_FILE(motion_path);
  const Character c = LoadCharacter(character_path);
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  const Motion all = ReadSkeletoolMotion(motion_path, c.skeleton.NumDofs());
  Motion motion;
  for (int f = 0; f < all.NumFrames(); f += 50) motion.frames.push_back(all.frames[f]);
  const auto poses = Poses(c, s, motion);
  const std::string path = testing::TempDir("bvh_writer_ddc") + "/ddc.bvh";
  const BvhWriteReport report = WriteBvh(path, s, poses);
  EXPECT_EQ(report.joints, 73);
  EXPECT_LT(report.max_offset_change_mm, 1e-6);
  double max_mm, max_rad;
  CompareWithReadBvh(path, 1.0, s, poses, &max_mm, &max_rad);
  EXPECT_LT(max_mm, 0.01);
  EXPECT_LT(max_rad, 1e-5);
}

TEST(BvhWriter, BcnAnimationRoundTripsThroughTheBvhReader) {
  const std::string path = testing::AssimpModelPath("X/BCN_Epileptic.X");
  DEEPCAP_REQUIRE_FILE(path);
  const Character c = ReadAssimpCharacter(path);
  const Motion all = ReadAssimpAnimation(path, c);
  Motion motion;
  for (int f = 0; f < all.NumFrames(); f += 10) motion.frames.push_back(all.frames[f]);
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  const auto poses = Poses(c, s, motion);
  const std::string out = testing::TempDir("bvh_writer_bcn") + "/bcn.bvh";
  WriteBvh(out, s, poses, {1000.0});
  double max_mm, max_rad;
  CompareWithReadBvh(out, 1000.0, s, poses, &max_mm, &max_rad);
  // In metres the positions are written to 1e-7 m.
  EXPECT_LT(max_mm, 0.01);
  EXPECT_LT(max_rad, 1e-5);
}

}  // namespace
}  // namespace deepcap
