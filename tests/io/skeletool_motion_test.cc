#include "io/skeletool_motion.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <limits>

#include "core/error.h"
#include "core/text_file.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr const char* kMotion =
    "Skeletool Motion File V1.0\n"  // 1
    "   0   0.5  -1.25  3\n"        // 2
    "   1   0.6  -1.5e-3  4\n"      // 3
    "   7   0.7  2  5\n";           // 4

std::string ParseError(const std::string& contents, int expected_dofs = -1) {
  try {
    ParseSkeletoolMotion("small.motion", contents, expected_dofs);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

void ExpectSameMotion(const Motion& a, const Motion& b) {
  EXPECT_EQ(a.frame_ids, b.frame_ids);
  ASSERT_EQ(a.NumFrames(), b.NumFrames());
  for (int f = 0; f < a.NumFrames(); ++f) {
    ASSERT_EQ(a.frames[f].size(), b.frames[f].size());
    for (int d = 0; d < a.frames[f].size(); ++d) {
      ASSERT_EQ(a.frames[f][d], b.frames[f][d]) << "frame " << f << " dof " << d;  // exact
    }
  }
}

TEST(SkeletoolMotion, ParsesFrames) {
  const Motion motion = ParseSkeletoolMotion("small.motion", kMotion);
  ASSERT_EQ(motion.NumFrames(), 3);
  EXPECT_EQ(motion.NumDofs(), 3);
  EXPECT_EQ(motion.frame_ids, (std::vector<int>{0, 1, 7}));
  EXPECT_EQ(motion.frames[1][1], -1.5e-3);
  EXPECT_EQ(motion.frames[2][2], 5);
  EXPECT_EQ(ParseSkeletoolMotion("small.motion", kMotion, 3).NumFrames(), 3);
  // A header alone is an empty motion.
  EXPECT_EQ(ParseSkeletoolMotion("empty.motion", "Skeletool Motion File V1.0\r\n").NumFrames(), 0);
}

TEST(SkeletoolMotion, LoadsDdcMotions) {
  const std::string path = testing::DdcPath("skeletoolToGTPose/poseAngles.motion");
  DEEPCAP_REQUIRE_FILE(path);
  const auto start = std::chrono::steady_clock::now();
  const Motion motion = ReadSkeletoolMotion(path, 107);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(motion.NumFrames(), 1000);
  EXPECT_EQ(motion.NumDofs(), 107);
  for (int f = 0; f < 1000; ++f) EXPECT_EQ(motion.frame_ids[f], f);
  EXPECT_EQ(motion.frames[0][0], 2.16378);
  EXPECT_EQ(motion.frames[0][1], 0.928809);
  EXPECT_EQ(motion.frames[999][0], 2.31222);
  // 107k numbers through std::from_chars: milliseconds; a generous bound for slow builds.
  EXPECT_LT(seconds, 2.0);
  RecordProperty("parse_ms", static_cast<int>(seconds * 1000));

  const std::string rest = testing::DdcPath("ddc.motion");
  DEEPCAP_REQUIRE_FILE(rest);
  const Motion rest_pose = ReadSkeletoolMotion(rest);
  EXPECT_EQ(rest_pose.NumFrames(), 1);
  EXPECT_EQ(rest_pose.NumDofs(), 107);
  EXPECT_EQ(rest_pose.frames[0][0], 0.440301);
}

TEST(SkeletoolMotion, CrlfAndLfParseIdentically) {
  const std::string path = testing::DdcPath("skeletoolToGTPose/poseAngles.motion");
  DEEPCAP_REQUIRE_FILE(path);
  std::string text = ReadFileToString(path);
  ASSERT_NE(text.find("\r\n"), std::string::npos);
  const Motion crlf = ParseSkeletoolMotion("crlf", text);
  text.erase(std::remove(text.begin(), text.end(), '\r'), text.end());
  ExpectSameMotion(crlf, ParseSkeletoolMotion("lf", text));
}

TEST(SkeletoolMotion, RoundTripIsExact) {
  const std::string dir = testing::TempDir("skeletool_motion");
  Motion motion;
  motion.frame_ids = {3, 4, 0};
  Eigen::VectorXd awkward(6);
  // Within kMaxMotionDofValue (1e300 is refused since the reader bounds DOFs).
  awkward << 0.1 + 0.2, 1.0 / 3.0, -1e-300, std::numeric_limits<double>::denorm_min(),
      999999.0 + 1.0 / 7.0, -0.0;
  motion.frames = {awkward, Eigen::VectorXd::Constant(6, 2.5),
                   Eigen::VectorXd::LinSpaced(6, -1, 1)};
  WriteSkeletoolMotion(dir + "/awkward.motion", motion);
  ExpectSameMotion(motion, ReadSkeletoolMotion(dir + "/awkward.motion"));

  const std::string path = testing::DdcPath("skeletoolToGTPose/poseAngles.motion");
  DEEPCAP_REQUIRE_FILE(path);
  const Motion ddc = ReadSkeletoolMotion(path);
  WriteSkeletoolMotion(dir + "/ddc.motion", ddc);
  ExpectSameMotion(ddc, ReadSkeletoolMotion(dir + "/ddc.motion"));
}

TEST(SkeletoolMotion, WriterRefusesRaggedFrames) {
  const std::string path = testing::TempDir("skeletool_motion_ragged") + "/m.motion";
  Motion motion;
  motion.frame_ids = {0, 1};
  motion.frames = {Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(2)};
  EXPECT_THROW(WriteSkeletoolMotion(path, motion), Error);
  motion.frame_ids = {0};
  EXPECT_THROW(WriteSkeletoolMotion(path, motion), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(SkeletoolMotion, WrongHeader) {
  EXPECT_THAT(ParseError("Skeletool Motion File V2.0\n0 1 2\n"),
              AllOf(HasSubstr("small.motion:1:"),
                    HasSubstr("expected header 'Skeletool Motion File V1.0'")));
  EXPECT_THAT(ParseError(""), AllOf(HasSubstr("small.motion:1:"), HasSubstr("file ends early")));
}

TEST(SkeletoolMotion, WrongDofCount) {
  const std::string ragged = std::string(kMotion) + "8 1 2\n";
  EXPECT_THAT(ParseError(ragged),
              AllOf(HasSubstr("small.motion:5:"), HasSubstr("expected 'frameIdx' and 3 DOF values"),
                    HasSubstr("found '2 DOF values'")));
  EXPECT_THAT(ParseError(kMotion, 107),
              AllOf(HasSubstr("small.motion:2:"), HasSubstr("107 DOF values"),
                    HasSubstr("found '3 DOF values'")));
}

TEST(SkeletoolMotion, BadNumbers) {
  EXPECT_THAT(ParseError("Skeletool Motion File V1.0\n0 1 2\n1 1 2..5\n"),
              AllOf(HasSubstr("small.motion:3:"), HasSubstr("DOF value"), HasSubstr("'2..5'")));
  EXPECT_THAT(ParseError("Skeletool Motion File V1.0\n0 1 2\nx 1 2\n"),
              AllOf(HasSubstr("small.motion:3:"), HasSubstr("frame index"), HasSubstr("'x'")));
  // Integral decimals are accepted as frame indices.
  EXPECT_EQ(ParseSkeletoolMotion("m", "Skeletool Motion File V1.0\n5.0 1 2\n").frame_ids[0], 5);
}

// Issue 15: NaN, inf and out-of-range DOF values were read as NaN and posed garbage.
TEST(SkeletoolMotion, RefusesNonFiniteDofValues) {
  for (const char* bad : {"nan", "NaN", "-inf", "inf", "infinity", "1e309"}) {
    EXPECT_THAT(ParseError(std::string("Skeletool Motion File V1.0\n0 1 2\n1 1 ") + bad + "\n"),
                AllOf(HasSubstr("small.motion:3: expected DOF value (a finite number), found '"),
                      HasSubstr(std::string(bad) + "'")));
  }
}

// Mutation check: a finite but absurd DOF (1e308, in ddc.motion or a pose --motion) was accepted
// and posed every mesh and marker as nan.
TEST(SkeletoolMotion, RefusesAbsurdDofValues) {
  for (const char* bad : {"1e308", "-1e308", "1000001"}) {
    EXPECT_THAT(ParseError(std::string("Skeletool Motion File V1.0\n0 1 2\n1 1 ") + bad + "\n"),
                HasSubstr(std::string("small.motion:3: expected DOF value 1 within +-1e6 "
                                      "(radians or mm), found '") +
                          bad + "'"));
  }
  // Large but real values (a 10 m root offset in mm, many turns) still read.
  EXPECT_EQ(ParseSkeletoolMotion("m", "Skeletool Motion File V1.0\n0 10000 -62.8\n").frames[0][0],
            10000.0);
}

// Issue 15: a repeated or negative frame index was accepted.
TEST(SkeletoolMotion, RefusesRepeatedAndNegativeFrameIndices) {
  EXPECT_THAT(ParseError(std::string(kMotion) + "1 0 0 0\n"),
              HasSubstr("small.motion:5: expected a frame index not used by an earlier line, "
                        "found '1'"));
  EXPECT_THAT(ParseError(std::string(kMotion) + "-3 0 0 0\n"),
              HasSubstr("small.motion:5: expected a frame index >= 0, found '-3'"));
}

// Issue 15: the rest pose (ddc.motion, read by the character) with a NaN DOF was accepted.
TEST(SkeletoolMotion, RefusesNanInTheDdcRestPose) {
  const std::string rest = testing::DdcPath("ddc.motion");
  DEEPCAP_REQUIRE_FILE(rest);
  std::string text = ReadFileToString(rest);
  // The first DOF value of line 2 (after the frame index).
  size_t at = text.find_first_not_of(" \t", text.find('\n') + 1);
  at = text.find_first_not_of(" \t", text.find_first_of(" \t", at));
  text.replace(at, text.find_first_of(" \t\r\n", at) - at, "nan");
  EXPECT_THAT(ParseError(text), HasSubstr("small.motion:2: expected DOF value (a finite number), "
                                          "found 'nan'"));
}

}  // namespace
}  // namespace deepcap
