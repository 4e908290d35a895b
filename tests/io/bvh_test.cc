#include "io/bvh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>

#include "core/error.h"
#include "model/kinematics.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

std::string WriteTemp(const std::string& dir_name, const std::string& contents) {
  const std::string path = testing::TempDir(dir_name) + "/test.bvh";
  std::ofstream(path) << contents;
  return path;
}

std::vector<Eigen::Vector3d> Positions(const Bvh& bvh, int frame) {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(bvh.skeleton, bvh.motion.frames[frame].data(), &world_from_joint);
  std::vector<Eigen::Vector3d> positions;
  for (int j : bvh.bvh_joint_last) positions.push_back(world_from_joint[j].translation);
  return positions;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadBvh(path, {10.0});
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

constexpr char kSmall[] = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Chest
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
  JOINT Leg
  {
    OFFSET 2 0 0
    CHANNELS 1 Xrotation
    End Site
    {
      OFFSET 0 -8 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.04
1 2 3 0 0 0 0 0 0 0
1 2 3 90 0 0 0 0 0 90
)";

TEST(BvhTest, SmallFileStructure) {
  const Bvh bvh = ReadBvh(WriteTemp("bvh_small", kSmall), {10.0});
  EXPECT_EQ(bvh.mm_per_unit, 10.0);
  EXPECT_DOUBLE_EQ(bvh.motion.fps, 25.0);
  EXPECT_DOUBLE_EQ(bvh.frame_time, 0.04);
  EXPECT_EQ(bvh.motion.NumFrames(), 2);
  EXPECT_EQ(bvh.motion.NumDofs(), 10);
  EXPECT_EQ(bvh.skeleton.NumJoints(), 12);  // 6 + 3 + 1 + 1 + 1
  EXPECT_EQ(bvh.bvh_joint_names,
            (std::vector<std::string>{"Hips", "Chest", "Chest_End", "Leg", "Leg_End"}));
  for (size_t i = 0; i < bvh.bvh_joint_names.size(); ++i)
    EXPECT_EQ(bvh.skeleton.joints[bvh.bvh_joint_last[i]].name, bvh.bvh_joint_names[i]);
  // The root chain: translations first, then rotations in channel order, last named "Hips".
  std::vector<std::string> root_chain;
  for (int j = 0; j < 6; ++j) root_chain.push_back(bvh.skeleton.joints[j].name);
  EXPECT_EQ(root_chain, (std::vector<std::string>{"Hips_tx", "Hips_ty", "Hips_tz", "Hips_rz",
                                                  "Hips_rx", "Hips"}));
  EXPECT_EQ(bvh.skeleton.joints[0].type, JointType::kPrismatic);
  EXPECT_EQ(bvh.skeleton.dofs[0].joints[0].weight, 1000.0);
  EXPECT_EQ(bvh.skeleton.FindDof("Hips_ry"), 5);
  // Translations are metres, angles radians.
  EXPECT_DOUBLE_EQ(bvh.motion.frames[1][0], 0.01);
  EXPECT_DOUBLE_EQ(bvh.motion.frames[1][3], M_PI / 2);
}

TEST(BvhTest, SmallFileJointPositionsByHand) {
  const Bvh bvh = ReadBvh(WriteTemp("bvh_small", kSmall), {10.0});
  // Frame 0: rest offsets in cm plus the root translation (1, 2, 3) cm.
  const std::vector<Eigen::Vector3d> rest = Positions(bvh, 0);
  const std::vector<Eigen::Vector3d> rest_expected = {
      {10, 20, 30}, {10, 120, 30}, {10, 170, 30}, {30, 20, 30}, {30, -60, 30}};
  // Frame 1: root Zrotation 90 maps (x, y, z) to (-y, x, z); Leg Xrotation 90 maps (0, -80, 0)
  // to (0, 0, -80) before the root's rotation, which leaves it unchanged.
  const std::vector<Eigen::Vector3d> posed = Positions(bvh, 1);
  const std::vector<Eigen::Vector3d> posed_expected = {
      {10, 20, 30}, {-90, 20, 30}, {-140, 20, 30}, {10, 40, 30}, {10, 40, -50}};
  for (size_t i = 0; i < rest.size(); ++i) {
    EXPECT_LT((rest[i] - rest_expected[i]).norm(), 1e-9) << bvh.bvh_joint_names[i];
    EXPECT_LT((posed[i] - posed_expected[i]).norm(), 1e-9) << bvh.bvh_joint_names[i];
  }
}

// One joint with three rotation channels in `order` and an End Site at (1, 2, 3).
std::string OneJoint(const std::string& order, const std::string& values) {
  return "HIERARCHY\nROOT A\n{\n  OFFSET 0 0 0\n  CHANNELS 3 " + order +
         "\n  End Site\n  {\n    OFFSET 1 2 3\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n" +
         values + "\n";
}

TEST(BvhTest, ChannelOrderFollowsBvhSemantics) {
  const double x = 30, y = -50, z = 70;  // degrees
  const auto rad = [](double d) { return d * M_PI / 180; };
  const Eigen::Matrix3d rx = Eigen::AngleAxisd(rad(x), Eigen::Vector3d::UnitX()).matrix();
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(rad(y), Eigen::Vector3d::UnitY()).matrix();
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(rad(z), Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Vector3d end(1, 2, 3);
  const Bvh zxy =
      ReadBvh(WriteTemp("bvh_zxy", OneJoint("Zrotation Xrotation Yrotation", "70 30 -50")), {1.0});
  const Bvh xyz =
      ReadBvh(WriteTemp("bvh_xyz", OneJoint("Xrotation Yrotation Zrotation", "30 -50 70")), {1.0});
  const Eigen::Vector3d zxy_end = Positions(zxy, 0)[1];
  const Eigen::Vector3d xyz_end = Positions(xyz, 0)[1];
  EXPECT_LT((zxy_end - rz * rx * ry * end).norm(), 1e-12);
  EXPECT_LT((xyz_end - rx * ry * rz * end).norm(), 1e-12);
  EXPECT_GT((zxy_end - xyz_end).norm(), 0.1);
  EXPECT_EQ(zxy.skeleton.joints[0].name, "A_rz");
  EXPECT_EQ(zxy.skeleton.joints[1].name, "A_rx");
  EXPECT_EQ(zxy.skeleton.joints[2].name, "A");
}

TEST(BvhTest, PositionChannelsAfterRotationsTranslateInTheParentFrame) {
  const std::string text =
      "HIERARCHY\nROOT A\n{\n  OFFSET 1 0 0\n  CHANNELS 4 Zrotation Xposition Yposition "
      "Zposition\n  End Site\n  {\n    OFFSET 1 0 0\n  }\n}\nMOTION\nFrames: 1\n"
      "Frame Time: 0.1\n90 5 6 7\n";
  const Bvh bvh = ReadBvh(WriteTemp("bvh_pos_after", text), {1.0});
  const std::vector<Eigen::Vector3d> p = Positions(bvh, 0);
  EXPECT_LT((p[0] - Eigen::Vector3d(6, 6, 7)).norm(), 1e-12);
  EXPECT_LT((p[1] - Eigen::Vector3d(6, 7, 7)).norm(), 1e-12);
}

TEST(BvhTest, Cmu0101) {
  const std::string path = testing::AssimpModelPath("BVH/01_01.bvh");
  DEEPCAP_REQUIRE_FILE(path);
  const Bvh bvh = ReadBvh(path);
  EXPECT_EQ(bvh.motion.NumFrames(), 2752);
  EXPECT_NEAR(bvh.motion.fps, 120.0, 0.01);
  EXPECT_DOUBLE_EQ(bvh.mm_per_unit, kCmuMillimetresPerUnit);
  EXPECT_NEAR(bvh.mm_per_unit, 56.444, 1e-3);
  // 31 joints (ROOT + JOINT) and 7 End Sites; 6 + 30 * 3 channels.
  EXPECT_EQ(bvh.bvh_joint_names.size(), 38u);
  int end_sites = 0;
  for (const std::string& name : bvh.bvh_joint_names)
    end_sites += name.size() > 4 && name.compare(name.size() - 4, 4, "_End") == 0;
  EXPECT_EQ(end_sites, 7);
  EXPECT_EQ(bvh.motion.NumDofs(), 96);
  EXPECT_EQ(bvh.skeleton.NumDofs(), 96);
  EXPECT_EQ(bvh.skeleton.joints[bvh.bvh_joint_last[0]].name, "Hips");
  EXPECT_GE(bvh.skeleton.FindJoint("LeftFoot"), 0);
  EXPECT_GE(bvh.skeleton.FindJoint("Head_End"), 0);
  // First value of frame 0 (Xposition 9.3722 units) in metres.
  EXPECT_NEAR(bvh.motion.frames[0][0], 9.3722 * kCmuMillimetresPerUnit / 1000, 1e-12);
}

TEST(BvhTest, Cmu0101BoneLengthsAreConstant) {
  const std::string path = testing::AssimpModelPath("BVH/01_01.bvh");
  DEEPCAP_REQUIRE_FILE(path);
  const Bvh bvh = ReadBvh(path);
  // Parent of each BVH joint in the BVH list, found through the skeleton's chains.
  std::vector<int> bvh_index_of_joint(bvh.skeleton.NumJoints(), -1);
  for (size_t i = 0; i < bvh.bvh_joint_last.size(); ++i)
    bvh_index_of_joint[bvh.bvh_joint_last[i]] = static_cast<int>(i);
  const std::vector<Eigen::Vector3d> rest = Positions(bvh, 0);
  std::vector<std::pair<int, int>> bones;  // (child, parent) BVH indices
  for (size_t i = 1; i < bvh.bvh_joint_last.size(); ++i) {
    int j = bvh.skeleton.joints[bvh.bvh_joint_last[i]].parent;
    while (j >= 0 && bvh_index_of_joint[j] < 0) j = bvh.skeleton.joints[j].parent;
    ASSERT_GE(j, 0);
    bones.emplace_back(static_cast<int>(i), bvh_index_of_joint[j]);
  }
  double max_length = 0;
  for (int f = 0; f < bvh.motion.NumFrames(); f += 7) {
    const std::vector<Eigen::Vector3d> p = Positions(bvh, f);
    for (const auto& [child, parent] : bones) {
      const double length = (p[child] - p[parent]).norm();
      EXPECT_NEAR(length, (rest[child] - rest[parent]).norm(), 1e-9)
          << bvh.bvh_joint_names[child] << " frame " << f;
      max_length = std::max(max_length, length);
    }
  }
  EXPECT_GT(max_length, 200.0);  // a shin is several tens of cm in mm
}

TEST(BvhTest, GuessesUnitsFromHeight) {
  EXPECT_EQ(GuessBvhMillimetresPerUnit(1.75), 1000.0);
  EXPECT_EQ(GuessBvhMillimetresPerUnit(25.0), kCmuMillimetresPerUnit);
  EXPECT_EQ(GuessBvhMillimetresPerUnit(33.0), kCmuMillimetresPerUnit);
  EXPECT_EQ(GuessBvhMillimetresPerUnit(170.0), 10.0);
  EXPECT_EQ(GuessBvhMillimetresPerUnit(1800.0), 1.0);
  const std::string boxing = testing::AssimpModelPath("BVH/Boxing_Toes.bvh");
  if (std::filesystem::exists(boxing)) {
    const Bvh bvh = ReadBvh(boxing);
    EXPECT_EQ(bvh.mm_per_unit, 10.0);
    EXPECT_EQ(bvh.bvh_joint_names.size(), 26u);  // 21 joints + 5 End Sites
    EXPECT_EQ(bvh.motion.NumFrames(), 3069);
    EXPECT_EQ(bvh.extra_frame_lines, 1);  // the file has 3070 frame lines
    EXPECT_DOUBLE_EQ(bvh.motion.fps, 100.0);
    BvhOptions strict;
    strict.max_extra_frames = 0;
    EXPECT_THROW(ReadBvh(boxing, strict), Error);
  }
}

TEST(BvhTest, HandlesCrlfAndFixedJoints) {
  std::string text =
      "HIERARCHY\r\nROOT A\r\n{\r\n OFFSET 0 0 0\r\n CHANNELS 0\r\n JOINT B {\r\n OFFSET 0 1 0\r\n"
      " CHANNELS 1 Zrotation\r\n End Site\r\n {\r\n OFFSET 1 0 0\r\n }\r\n }\r\n}\r\nMOTION\r\n"
      "Frames: 1\r\nFrame Time: 0.5\r\n90\r\n";
  const Bvh bvh = ReadBvh(WriteTemp("bvh_crlf", text), {1.0});
  EXPECT_EQ(bvh.skeleton.NumJoints(), 3);
  EXPECT_EQ(bvh.skeleton.NumDofs(), 1);
  const std::vector<Eigen::Vector3d> p = Positions(bvh, 0);
  EXPECT_LT((p[2] - Eigen::Vector3d(0, 2, 0)).norm(), 1e-12);
}

// Issue 15: a `Frames:` count well below the rows was accepted without a word (the rows beyond it
// dropped); above the rows it named neither the count nor the rows.
TEST(BvhTest, FrameCountMustMatchTheRows) {
  std::string text = kSmall;
  text.replace(text.find("Frames: 2"), 9, "Frames: 0");
  text += "1 2 3 0 0 0 0 0 0 0\n1 2 3 0 0 0 0 0 0 0\n";  // 4 rows
  const std::string fewer = WriteTemp("bvh_fewer_declared", text);
  EXPECT_THAT(ErrorOf(fewer),
              HasSubstr(fewer + ":28: expected 0 frame rows ('Frames: 0'), found '4 rows'"));
  text = kSmall;
  text.replace(text.find("Frames: 2"), 9, "Frames: 9");
  const std::string more = WriteTemp("bvh_more_declared", text);
  EXPECT_THAT(ErrorOf(more), HasSubstr(more + ":30: expected 9 frame rows ('Frames: 9'), found "
                                              "'2 rows, then the end of the file'"));
}

// Issue 15: NaN or inf in an OFFSET or a frame value was read and posed NaN.
TEST(BvhTest, RefusesNonFiniteNumbers) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"OFFSET 0 10 0", "OFFSET 0 nan 0"},
      {"OFFSET 2 0 0", "OFFSET 2 0 -inf"},
      {"1 2 3 90 0 0 0 0 0 90", "1 2 3 90 0 0 NaN 0 0 90"},
      {"1 2 3 90 0 0 0 0 0 90", "1 2 3 90 0 0 0 0 0 1e999"},
  };
  const std::vector<std::string> messages = {
      ":8: expected an OFFSET value (a finite number), found 'nan'",
      ":17: expected an OFFSET value (a finite number), found '-inf'",
      ":29: expected a channel value (a finite number), found 'NaN'",
      ":29: expected a channel value (a finite number), found '1e999'",
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    std::string text = kSmall;
    text.replace(text.find(cases[i].first), cases[i].first.size(), cases[i].second);
    const std::string path = WriteTemp("bvh_non_finite", text);
    EXPECT_THAT(ErrorOf(path), HasSubstr(path + messages[i])) << cases[i].second;
  }
}

// Mutation check: a finite channel value of 1e308 was accepted and posed joints as nan.
TEST(BvhTest, RefusesAbsurdChannelValues) {
  std::string text = kSmall;
  const std::string row = "1 2 3 90 0 0 0 0 0 90";
  text.replace(text.find(row), row.size(), "1 2 3 90 0 0 0 0 0 1e308");
  const std::string path = WriteTemp("bvh_absurd", text);
  EXPECT_THAT(ErrorOf(path),
              HasSubstr(path + ":29: expected channel values within +-1e6 (DOFs in m or radians) "
                               "in frame "));
  EXPECT_THAT(ErrorOf(path), HasSubstr("found '1e308'"));
}

TEST(BvhTest, BadInputs) {
  struct Case {
    std::string from, to, message;
  };
  const std::vector<Case> cases = {
      {"HIERARCHY", "HIERARCHIE", ":1: expected 'HIERARCHY', found 'HIERARCHIE'"},
      {"OFFSET 0 10 0", "OFFSET 0 1O 0", ":8: expected an OFFSET value (a number), found '1O'"},
      {"CHANNELS 1 Xrotation", "CHANNELS 1 Wrotation",
       ":18: expected a channel name (Xposition ... Zrotation), found 'Wrotation'"},
      {"CHANNELS 1 Xrotation", "CHANNELS 2 Xrotation",
       ":19: expected a channel name (Xposition ... Zrotation), found 'End'"},
      {"1 2 3 90 0 0 0 0 0 90", "1 2 3 90 0 0 0 0 0", ":29: expected 10 channel values in frame 1"},
      {"1 2 3 90 0 0 0 0 0 90", "1 2 3 90 0 0 x 0 0 90", ":29: expected a channel value"},
      {"Frames: 2", "Frames: 3",
       ":30: expected 3 frame rows ('Frames: 3'), found '2 rows, then the end of the file'"},
      {"Frames: 2", "Frame: 2", ":26: expected 'Frames:', found 'Frame:'"},
      {"Frame Time: 0.04", "Frame Time: 0", ":27: expected a frame time > 0"},
  };
  for (const Case& c : cases) {
    std::string text = kSmall;
    const size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    const std::string path = WriteTemp("bvh_bad", text);
    const std::string message = ErrorOf(path);
    EXPECT_THAT(message, HasSubstr(path + c.message)) << c.to;
  }
  // One frame line more than declared (an exporter's off-by-one): ignored by default, an error
  // when strict.
  {
    std::string text = kSmall;
    text.replace(text.find("Frames: 2"), 9, "Frames: 1");
    const std::string path = WriteTemp("bvh_extra", text);
    const Bvh bvh = ReadBvh(path, {10.0});
    EXPECT_EQ(bvh.motion.NumFrames(), 1);
    EXPECT_EQ(bvh.extra_frame_lines, 1);
    BvhOptions strict{10.0};
    strict.max_extra_frames = 0;
    try {
      ReadBvh(path, strict);
      ADD_FAILURE();
    } catch (const Error& e) {
      EXPECT_THAT(e.what(),
                  HasSubstr(path + ":29: expected 1 frame rows ('Frames: 1'), found '2 rows'"));
    }
    text = kSmall;
    text += "1 2 3\n";
    const std::string bad_extra = WriteTemp("bvh_extra_bad", text);
    EXPECT_THAT(ErrorOf(bad_extra),
                HasSubstr(bad_extra + ":30: expected 10 channel values in an extra frame line"));
  }
  // Truncated hierarchy.
  std::string truncated = kSmall;
  truncated.resize(truncated.find("  JOINT Leg"));
  const std::string path = WriteTemp("bvh_truncated", truncated);
  EXPECT_THAT(ErrorOf(path), HasSubstr(path + ":14: expected JOINT, End Site or '}' (file ends"));
  EXPECT_THAT(ErrorOf("/nonexistent/x.bvh"), HasSubstr("/nonexistent/x.bvh: cannot open"));
  // Absurd nesting is refused, not a stack overflow.
  std::string deep = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < 100000; ++i) deep += "JOINT J\n{\nOFFSET 0 0 0\n";
  const std::string deep_path = WriteTemp("bvh_deep", deep);
  EXPECT_THAT(ErrorOf(deep_path),
              HasSubstr(deep_path + ":773: expected joints nested at most 256"));
}

}  // namespace
}  // namespace deepcap
