#include "io/skeletool_skeleton.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <functional>

#include "core/error.h"
#include "core/text_file.h"
#include "test_data.h"
#include "text_edit.h"

namespace deepcap {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// Line numbers of this text are used by the bad-input tests below.
constexpr const char* kSmallSkeleton =
    "Skeletool Skeleton Definition V1.0\n"           // 1
    "joints: 4\n"                                    // 2
    "  Root_tx prismatic none 0 400 69 1 0 0 1.0\n"  // 3
    "  Root_ry revolute Root_tx 0 0 0 0 2 0 1.0\n"   // 4
    "  Arm_rx revolute Root_ry 10 0 0 1 0 0 1.5\n"   // 5
    "  Arm_ry revolute Arm_rx 0 0 0 1 2 3 1.0\n"     // 6
    "markers: 2\n"                                   // 7
    "  Hand Arm point 1 2 3\n"                       // 8
    "  Head Root_ry point 4 5 6 7.5 1 0 0.5\n"       // 9
    "scaling joints: 1\n"                            // 10
    "  ArmGroup 2\n"                                 // 11
    "    Arm_rx\n"                                   // 12
    "    Arm_ry\n"                                   // 13
    "dofs: 3\n"                                      // 14
    "  tx 1\n"                                       // 15
    "    limits -1 1\n"                              // 16
    "    Root_tx 1000\n"                             // 17
    "  arm 2\n"                                      // 18
    "    nolimits\n"                                 // 19
    "    Arm 0.5\n"                                  // 20
    "    Arm_ry 0.25\n"                              // 21
    "  ry 1\n"                                       // 22
    "    nolimits\n"                                 // 23
    "    Root_ry 3\n"                                // 24
    "textureEntries: 0\n";                           // 25

using testing::Replace;

std::string ErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

std::string ParseError(const std::string& contents) {
  return ErrorOf([&] { ParseSkeletoolSkeleton("small.skeleton", contents); });
}

std::string WithoutCarriageReturns(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), '\r'), text.end());
  return text;
}

void ExpectSameSkeleton(const Skeleton& a, const Skeleton& b) {
  ASSERT_EQ(a.NumJoints(), b.NumJoints());
  for (int j = 0; j < a.NumJoints(); ++j) {
    SCOPED_TRACE(a.joints[j].name);
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].type, b.joints[j].type);
    EXPECT_EQ(a.joints[j].parent, b.joints[j].parent);
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset);  // exact
    EXPECT_EQ(a.joints[j].axis, b.joints[j].axis);
    EXPECT_EQ(a.joints[j].scale, b.joints[j].scale);
  }
  ASSERT_EQ(a.NumMarkers(), b.NumMarkers());
  for (int m = 0; m < a.NumMarkers(); ++m) {
    SCOPED_TRACE(a.markers[m].name);
    EXPECT_EQ(a.markers[m].name, b.markers[m].name);
    EXPECT_EQ(a.markers[m].joint, b.markers[m].joint);
    EXPECT_EQ(a.markers[m].offset, b.markers[m].offset);
    EXPECT_EQ(a.markers[m].size, b.markers[m].size);
    EXPECT_EQ(a.markers[m].color, b.markers[m].color);
  }
  ASSERT_EQ(a.NumDofs(), b.NumDofs());
  for (int d = 0; d < a.NumDofs(); ++d) {
    SCOPED_TRACE(a.dofs[d].name);
    EXPECT_EQ(a.dofs[d].name, b.dofs[d].name);
    EXPECT_EQ(a.dofs[d].has_limits, b.dofs[d].has_limits);
    EXPECT_EQ(a.dofs[d].lower, b.dofs[d].lower);
    EXPECT_EQ(a.dofs[d].upper, b.dofs[d].upper);
    ASSERT_EQ(a.dofs[d].joints.size(), b.dofs[d].joints.size());
    for (size_t k = 0; k < a.dofs[d].joints.size(); ++k) {
      EXPECT_EQ(a.dofs[d].joints[k].joint, b.dofs[d].joints[k].joint);
      EXPECT_EQ(a.dofs[d].joints[k].weight, b.dofs[d].joints[k].weight);
    }
  }
}

TEST(SkeletoolSkeleton, ParsesAllSections) {
  const Skeleton s = ParseSkeletoolSkeleton("small.skeleton", kSmallSkeleton);
  ASSERT_EQ(s.NumJoints(), 4);
  EXPECT_EQ(s.joints[0].type, JointType::kPrismatic);
  EXPECT_EQ(s.joints[0].parent, -1);
  EXPECT_EQ(s.joints[0].offset, Eigen::Vector3d(0, 400, 69));
  EXPECT_EQ(s.joints[1].parent, 0);
  EXPECT_EQ(s.joints[1].axis, Eigen::Vector3d(0, 1, 0));  // normalised from (0, 2, 0)
  EXPECT_EQ(s.joints[2].scale, 1.5);
  EXPECT_NEAR((s.joints[3].axis - Eigen::Vector3d(1, 2, 3).normalized()).norm(), 0, 1e-15);

  ASSERT_EQ(s.NumMarkers(), 2);
  EXPECT_EQ(s.markers[0].joint, 2);  // "Arm": first joint starting with it
  EXPECT_EQ(s.markers[0].offset, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.markers[0].size, 0.0);
  EXPECT_EQ(s.markers[1].joint, 1);
  EXPECT_EQ(s.markers[1].size, 7.5);
  EXPECT_EQ(s.markers[1].color, Eigen::Vector3d(1, 0, 0.5));

  ASSERT_EQ(s.NumDofs(), 3);
  EXPECT_TRUE(s.dofs[0].has_limits);
  EXPECT_EQ(s.dofs[0].lower, -1);
  EXPECT_EQ(s.dofs[0].upper, 1);
  EXPECT_EQ(s.dofs[0].joints[0].weight, 1000);
  EXPECT_FALSE(s.dofs[1].has_limits);
  ASSERT_EQ(s.dofs[1].joints.size(), 2u);
  EXPECT_EQ(s.dofs[1].joints[0].joint, 2);  // prefix "Arm" -> Arm_rx (first match)
  EXPECT_EQ(s.dofs[1].joints[1].joint, 3);
  // Finalize() ran: the drivers table is built.
  ASSERT_EQ(s.drivers().size(), 4u);
  ASSERT_EQ(s.drivers()[3].size(), 1u);
  EXPECT_EQ(s.drivers()[3][0].dof, 1);
  EXPECT_EQ(s.drivers()[3][0].weight, 0.25);
}

TEST(SkeletoolSkeleton, TabsBlankLinesAndNoTrailer) {
  std::string text = Replace(kSmallSkeleton, "  Root_ry revolute", "\tRoot_ry\trevolute\t");
  text = Replace(text, "markers: 2\n", "\n\nmarkers: 2\n");
  text = Replace(text, "textureEntries: 0\n", "");
  ExpectSameSkeleton(ParseSkeletoolSkeleton("a", text),
                     ParseSkeletoolSkeleton("b", kSmallSkeleton));
}

TEST(SkeletoolSkeleton, LoadsDdcSkeleton) {
  const std::string path = testing::DdcPath("ddc.skeleton");
  DEEPCAP_REQUIRE_FILE(path);
  ASSERT_NE(ReadFileToString(path).find("\r\n"), std::string::npos);  // the sample is CRLF
  const Skeleton s = ReadSkeletoolSkeleton(path);
  EXPECT_EQ(s.NumJoints(), 173);
  EXPECT_EQ(s.NumMarkers(), 97);
  EXPECT_EQ(s.NumDofs(), 107);

  EXPECT_EQ(s.joints[0].name, "Root_tx");
  EXPECT_EQ(s.joints[0].type, JointType::kPrismatic);
  EXPECT_EQ(s.joints[0].parent, -1);
  EXPECT_EQ(s.joints[0].offset, Eigen::Vector3d(0, 400, 69));
  const int spine3_ty = s.FindJoint("Spine3_ty");
  ASSERT_GE(spine3_ty, 0);
  EXPECT_EQ(s.joints[spine3_ty].parent, s.FindJoint("GlobalScale"));
  EXPECT_EQ(s.joints[spine3_ty].offset, Eigen::Vector3d(0, -99.0569, -8.85875));
  EXPECT_EQ(s.joints[spine3_ty].axis, Eigen::Vector3d(0, -1, 0));
  for (const Joint& joint : s.joints) EXPECT_NEAR(joint.axis.norm(), 1.0, 1e-12) << joint.name;

  const Dof& translate_x = s.dofs[s.FindDof("translate_x")];
  ASSERT_EQ(translate_x.joints.size(), 1u);
  EXPECT_EQ(s.joints[translate_x.joints[0].joint].name, "Root_tx");
  EXPECT_EQ(translate_x.joints[0].weight, 1000);
  EXPECT_FALSE(translate_x.has_limits);
  EXPECT_EQ(s.dofs[s.FindDof("rotate_y")].joints[0].weight, 3);

  const int twist = s.FindDof("spine_twist");
  ASSERT_GE(twist, 0);
  const std::vector<std::string> names = {"Spine4_ry", "Spine3_ry", "Spine2_ry", "Spine1_ry",
                                          "Spine_ry"};
  const std::vector<double> weights = {0, 0.1, 0.6, 0.2, 0.1};
  ASSERT_EQ(s.dofs[twist].joints.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(s.joints[s.dofs[twist].joints[k].joint].name, names[k]);
    EXPECT_EQ(s.dofs[twist].joints[k].weight, weights[k]);
  }
  const Dof& lean = s.dofs[s.FindDof("spine_lean")];
  EXPECT_TRUE(lean.has_limits);
  EXPECT_EQ(lean.lower, -0.55);
  EXPECT_EQ(lean.upper, 0.55);

  const Marker& marker = s.markers[s.FindMarker("LeftBody01")];
  EXPECT_EQ(s.joints[marker.joint].name, "LeftLegScale");
  EXPECT_EQ(marker.offset, Eigen::Vector3d(-68.3302, -90.0104, 18.459));  // as written
  EXPECT_EQ(marker.size, 147.43);
  EXPECT_EQ(marker.color, Eigen::Vector3d(1, 1, 0));
}

TEST(SkeletoolSkeleton, ExactNamesWinOverThePrefixRule) {
  const std::string path = testing::DdcPath("ddc.skeleton");
  DEEPCAP_REQUIRE_FILE(path);
  const Skeleton s = ReadSkeletoolSkeleton(path);
  // LeftHandIndex1_tz comes first in the file and starts with "LeftHandIndex1": the original's
  // first-prefix rule would wire the flexion DOF to the knuckle-offset joint.
  const int exact = s.FindJoint("LeftHandIndex1");
  const int prefix_first = s.FindJoint("LeftHandIndex1_tz");
  ASSERT_GE(exact, 0);
  ASSERT_GE(prefix_first, 0);
  ASSERT_LT(prefix_first, exact);
  const Dof& flex = s.dofs[s.FindDof("left_index_flex1")];
  bool drives_exact = false;
  for (const DofJoint& dj : flex.joints) {
    EXPECT_NE(dj.joint, prefix_first);
    drives_exact |= dj.joint == exact;
  }
  EXPECT_TRUE(drives_exact);
  // All ten flex1 DOFs that the prefix rule miswires.
  for (const char* side : {"left", "right"}) {
    for (const char* finger : {"index", "middle", "ring", "pinky", "thumb"}) {
      const std::string dof_name = std::string(side) + "_" + finger + "_flex1";
      std::string joint_name = std::string(side) == "left" ? "LeftHand" : "RightHand";
      joint_name += static_cast<char>(std::toupper(finger[0]));
      joint_name += std::string(finger + 1) + "1";
      const int d = s.FindDof(dof_name);
      ASSERT_GE(d, 0) << dof_name;
      bool found = false;
      for (const DofJoint& dj : s.dofs[d].joints) found |= s.joints[dj.joint].name == joint_name;
      EXPECT_TRUE(found) << dof_name << " should drive " << joint_name;
    }
  }
}

TEST(SkeletoolSkeleton, CrlfAndLfParseIdentically) {
  const std::string path = testing::DdcPath("ddc.skeleton");
  DEEPCAP_REQUIRE_FILE(path);
  const std::string crlf = ReadFileToString(path);
  ExpectSameSkeleton(ParseSkeletoolSkeleton("crlf", crlf),
                     ParseSkeletoolSkeleton("lf", WithoutCarriageReturns(crlf)));
}

TEST(SkeletoolSkeleton, RoundTripIsExact) {
  const std::string dir = testing::TempDir("skeletool_skeleton");
  const Skeleton small = ParseSkeletoolSkeleton("small.skeleton", kSmallSkeleton);
  WriteSkeletoolSkeleton(dir + "/small.skeleton", small);
  ExpectSameSkeleton(small, ReadSkeletoolSkeleton(dir + "/small.skeleton"));

  const std::string path = testing::DdcPath("ddc.skeleton");
  DEEPCAP_REQUIRE_FILE(path);
  const Skeleton ddc = ReadSkeletoolSkeleton(path);
  WriteSkeletoolSkeleton(dir + "/ddc.skeleton", ddc);
  const Skeleton again = ReadSkeletoolSkeleton(dir + "/ddc.skeleton");
  ExpectSameSkeleton(ddc, again);
  // Writing what was read back gives the same bytes.
  WriteSkeletoolSkeleton(dir + "/again.skeleton", again);
  EXPECT_EQ(ReadFileToString(dir + "/ddc.skeleton"), ReadFileToString(dir + "/again.skeleton"));
}

TEST(SkeletoolSkeleton, RoundTripKeepsAwkwardNumbers) {
  Skeleton s = ParseSkeletoolSkeleton("small.skeleton", kSmallSkeleton);
  s.joints[2].offset = Eigen::Vector3d(1.0 / 3.0, -1e-300, 123456789.123456789);
  s.joints[2].axis = Eigen::Vector3d(0.1, 0.7, -0.3).normalized();
  s.joints[2].scale = 0.1 + 0.2;
  s.dofs[1].joints[0].weight = 2.0 / 7.0;
  s.markers[0].color = Eigen::Vector3d(0.1, 0.2, 0.3);
  const std::string path = testing::TempDir("skeletool_skeleton_awkward") + "/s.skeleton";
  WriteSkeletoolSkeleton(path, s);
  ExpectSameSkeleton(s, ReadSkeletoolSkeleton(path));
}

TEST(SkeletoolSkeleton, WriterRefusesWhatTheFormatCannotHold) {
  const std::string dir = testing::TempDir("skeletool_skeleton_refuse");
  Skeleton s = ParseSkeletoolSkeleton("small.skeleton", kSmallSkeleton);
  s.joints[1].orientation = Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal());
  EXPECT_THAT(ErrorOf([&] { WriteSkeletoolSkeleton(dir + "/a.skeleton", s); }),
              AllOf(HasSubstr("a.skeleton"), HasSubstr("Root_ry"), HasSubstr("orientation")));
  s = ParseSkeletoolSkeleton("small.skeleton", kSmallSkeleton);
  s.joints[1].name = "Root ry";
  EXPECT_THAT(ErrorOf([&] { WriteSkeletoolSkeleton(dir + "/a.skeleton", s); }),
              HasSubstr("whitespace"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.skeleton"));
}

TEST(SkeletoolSkeleton, WrongHeader) {
  EXPECT_THAT(
      ParseError(Replace(kSmallSkeleton, "Definition V1.0", "Definition V0.9")),
      AllOf(HasSubstr("small.skeleton:1:"),
            HasSubstr("expected header 'Skeletool Skeleton Definition V1.0'"), HasSubstr("V0.9")));
  EXPECT_THAT(ParseError(""), AllOf(HasSubstr("small.skeleton:1:"), HasSubstr("header")));
}

TEST(SkeletoolSkeleton, TruncatedFile) {
  const std::string text = kSmallSkeleton;
  // Cut after the first DOF's limits line (line 16).
  const std::string cut = text.substr(0, text.find("    Root_tx 1000"));
  EXPECT_THAT(ParseError(cut),
              AllOf(HasSubstr("small.skeleton:17:"), HasSubstr("joint 1 of 1 of DOF 'tx'"),
                    HasSubstr("file ends early")));
  const std::string cut_joints = text.substr(0, text.find("  Arm_rx"));
  EXPECT_THAT(ParseError(cut_joints),
              AllOf(HasSubstr("small.skeleton:5:"), HasSubstr("joint 3 of 4")));
}

TEST(SkeletoolSkeleton, BadNumber) {
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "10 0 0 1 0 0 1.5", "10 0 0 1 0 0 1.5x")),
              AllOf(HasSubstr("small.skeleton:5:"), HasSubstr("expected joint scale"),
                    HasSubstr("'1.5x'")));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "Arm_ry 0.25", "Arm_ry quarter")),
              AllOf(HasSubstr("small.skeleton:21:"), HasSubstr("DOF weight")));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "limits -1 1", "limits -1 one")),
              AllOf(HasSubstr("small.skeleton:16:"), HasSubstr("upper DOF limit")));
}

// Issue 15: a NaN joint offset or DOF weight was read and posed NaN.
TEST(SkeletoolSkeleton, RefusesNonFiniteNumbers) {
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "Root_ry 10 0 0", "Root_ry nan 0 0")),
              HasSubstr("small.skeleton:5: expected joint offset (a finite number), found 'nan'"));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "Arm_ry 0.25", "Arm_ry inf")),
              HasSubstr("small.skeleton:21: expected DOF weight (a finite number), found 'inf'"));
  EXPECT_THAT(
      ParseError(Replace(kSmallSkeleton, "Hand Arm point 1 2 3", "Hand Arm point 1 2 -inf")),
      HasSubstr("small.skeleton:8: expected marker offset (a finite number)"));
  // The shared DDC skeleton, one offset made NaN.
  const std::string path = testing::DdcPath("ddc.skeleton");
  DEEPCAP_REQUIRE_FILE(path);
  std::string text = ReadFileToString(path);
  const size_t joints = text.find("joints:");
  ASSERT_NE(joints, std::string::npos);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + joints, '\n')) + 1;
  // Line `line` is the first joint: name type parent ox ...; its ox becomes NaN.
  size_t at = text.find('\n', joints) + 1;
  for (int field = 0; field < 3; ++field)
    at =
        text.find_first_not_of(" \t", text.find_first_of(" \t", text.find_first_not_of(" \t", at)));
  text.replace(at, text.find_first_of(" \t", at) - at, "NaN");
  EXPECT_THAT(ParseError(text),
              HasSubstr("small.skeleton:" + std::to_string(line) +
                        ": expected joint offset (a finite number), found 'NaN'"));
}

TEST(SkeletoolSkeleton, WrongCount) {
  // One joint announced too many: the markers line is read as joint 5.
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "joints: 4", "joints: 5")),
              AllOf(HasSubstr("small.skeleton:7:"), HasSubstr("joint 5 of 5"),
                    HasSubstr("10 fields"), HasSubstr("markers: 2")));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "dofs: 3", "dofs: 2")),
              AllOf(HasSubstr("small.skeleton:22:"), HasSubstr("'textureEntries: T'")));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "markers: 2", "markers: -2")),
              AllOf(HasSubstr("small.skeleton:7:"), HasSubstr("'markers: N'")));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "  arm 2", "  arm 3")),
              AllOf(HasSubstr("small.skeleton:22:"), HasSubstr("DOF 'arm'"), HasSubstr("'ry'")));
}

TEST(SkeletoolSkeleton, UnknownJointNames) {
  EXPECT_THAT(
      ParseError(Replace(kSmallSkeleton, "    Arm_ry 0.25", "    Leg_ry 0.25")),
      AllOf(HasSubstr("small.skeleton:21:"), HasSubstr("DOF 'arm'"), HasSubstr("'Leg_ry'")));
  EXPECT_THAT(
      ParseError(Replace(kSmallSkeleton, "Hand Arm point", "Hand Leg point")),
      AllOf(HasSubstr("small.skeleton:8:"), HasSubstr("marker 'Hand'"), HasSubstr("'Leg'")));
  EXPECT_THAT(
      ParseError(Replace(kSmallSkeleton, "Arm_rx revolute Root_ry", "Arm_rx revolute Root")),
      AllOf(HasSubstr("small.skeleton:5:"), HasSubstr("parent of joint 'Arm_rx'"),
            HasSubstr("'Root'")));  // parents need exact names
  EXPECT_THAT(
      ParseError(Replace(kSmallSkeleton, "Root_ry revolute Root_tx", "Root_ry revolute Arm_rx")),
      AllOf(HasSubstr("small.skeleton:4:"), HasSubstr("listed before it")));
}

TEST(SkeletoolSkeleton, OtherBadInput) {
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "Root_ry revolute", "Root_ry hinge")),
              AllOf(HasSubstr("small.skeleton:4:"), HasSubstr("'revolute' or 'prismatic'")));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "0 0 0 0 2 0 1.0", "0 0 0 0 0 0 1.0")),
              AllOf(HasSubstr("small.skeleton:4:"), HasSubstr("non-zero")));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "none 0 400 69 1 0 0", "none 0 400 69 2 0 0")),
              AllOf(HasSubstr("small.skeleton:3:"), HasSubstr("unit axis")));
  EXPECT_THAT(
      ParseError(Replace(kSmallSkeleton, "    nolimits\n    Arm 0.5", "    free\n    Arm 0.5")),
      AllOf(HasSubstr("small.skeleton:19:"), HasSubstr("'nolimits'")));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "Hand Arm point", "Hand Arm oriented")),
              AllOf(HasSubstr("small.skeleton:8:"), HasSubstr("marker type 'point'")));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "  Arm_ry revolute", "  Arm_rx revolute")),
              AllOf(HasSubstr("small.skeleton:6:"), HasSubstr("not used by an earlier joint")));
  EXPECT_THAT(ParseError(Replace(kSmallSkeleton, "    Arm_rx\n    Arm_ry\n", "    Arm_rx\n")),
              AllOf(HasSubstr("small.skeleton:13:"), HasSubstr("one joint name")));
  EXPECT_THAT(ErrorOf([] { ReadSkeletoolSkeleton("/nonexistent/x.skeleton"); }),
              HasSubstr("/nonexistent/x.skeleton"));
}

}  // namespace
}  // namespace deepcap
