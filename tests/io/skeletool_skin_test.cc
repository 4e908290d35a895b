#include "io/skeletool_skin.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "core/error.h"
#include "core/text_file.h"
#include "io/skeletool_skeleton.h"
#include "test_data.h"
#include "text_edit.h"

namespace deepcap {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr const char* kSkeleton =
    "Skeletool Skeleton Definition V1.0\n"
    "joints: 5\n"
    "  Root_tx prismatic none 0 0 0 1 0 0 1\n"
    "  Spine_ry revolute Root_tx 0 100 0 0 1 0 1\n"
    "  Spine_rx revolute Spine_ry 0 0 0 1 0 0 1\n"
    "  Arm revolute Spine_rx 100 0 0 0 0 1 1\n"
    "  Arm_rz revolute Arm 0 0 0 0 0 1 1\n"
    "markers: 0\n"
    "scaling joints: 0\n"
    "dofs: 0\n";

constexpr const char* kSkin =
    "Skeletool character skinning file V1.0\n"  // 1
    "bones:\n"                                  // 2
    "   Root Spine Arm\n"                       // 3
    "vertex weights:\n"                         // 4
    "0 0 1\n"                                   // 5
    "1 1 0.25 2 0.75\n"                         // 6
    "2 2 0.5 1 0.3 0 0.2\n";                    // 7

Skeleton SmallSkeleton() { return ParseSkeletoolSkeleton("small.skeleton", kSkeleton); }

using testing::Replace;

std::string ParseError(const std::string& contents, int expected_vertices = -1) {
  try {
    ParseSkeletoolSkin("small.skin", contents, SmallSkeleton(), expected_vertices);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

void ExpectSameSkin(const Skin& a, const Skin& b) {
  EXPECT_EQ(a.bone_names, b.bone_names);
  EXPECT_EQ(a.bone_joint, b.bone_joint);
  EXPECT_EQ(a.vertex_begin, b.vertex_begin);
  EXPECT_EQ(a.influence_bone, b.influence_bone);
  EXPECT_EQ(a.influence_weight, b.influence_weight);  // exact
}

TEST(SkeletoolSkin, ParsesBonesAndWeights) {
  const Skeleton skeleton = SmallSkeleton();
  const Skin skin = ParseSkeletoolSkin("small.skin", kSkin, skeleton);
  ASSERT_EQ(skin.NumBones(), 3);
  EXPECT_EQ(skin.bone_joint[0], skeleton.FindJoint("Root_tx"));   // prefix
  EXPECT_EQ(skin.bone_joint[1], skeleton.FindJoint("Spine_rx"));  // prefix, last match
  EXPECT_EQ(skin.bone_joint[2], skeleton.FindJoint("Arm"));       // exact beats Arm_rz
  ASSERT_EQ(skin.NumVertices(), 3);
  EXPECT_EQ(skin.MaxInfluences(), 3);
  EXPECT_EQ(skin.vertex_begin, (std::vector<int>{0, 1, 3, 6}));
  EXPECT_EQ(skin.influence_bone, (std::vector<int>{0, 1, 2, 2, 1, 0}));
  EXPECT_EQ(skin.influence_weight, (std::vector<double>{1, 0.25, 0.75, 0.5, 0.3, 0.2}));
  EXPECT_EQ(ParseSkeletoolSkin("small.skin", kSkin, skeleton, 3).NumVertices(), 3);
}

TEST(SkeletoolSkin, LoadsDdcSkin) {
  const std::string skeleton_path = testing::DdcPath("ddc.skeleton");
  const std::string path = testing::DdcPath("ddc.skin");
  DEEPCAP_REQUIRE_FILE(skeleton_path);
  DEEPCAP_REQUIRE_FILE(path);
  const Skeleton skeleton = ReadSkeletoolSkeleton(skeleton_path);
  const Skin skin = ReadSkeletoolSkin(path, skeleton, 5514);
  EXPECT_EQ(skin.NumVertices(), 5514);
  EXPECT_EQ(skin.NumBones(), 69);
  EXPECT_EQ(skin.MaxInfluences(), 6);
  for (int i = 0; i < skin.NumVertices(); ++i) {
    ASSERT_EQ(skin.vertex_begin[i + 1] - skin.vertex_begin[i], 6) << "vertex " << i;
  }
  auto joint_of = [&](const std::string& bone) {
    const auto it = std::find(skin.bone_names.begin(), skin.bone_names.end(), bone);
    EXPECT_NE(it, skin.bone_names.end()) << bone;
    return skeleton.joints[skin.bone_joint[it - skin.bone_names.begin()]].name;
  };
  EXPECT_EQ(joint_of("GlobalScale"), "GlobalScale");
  EXPECT_EQ(joint_of("Spine4"), "Spine4_rx");  // last of Spine4_ry, Spine4_rz, Spine4_rx
  EXPECT_EQ(joint_of("LeftHandIndex1"), "LeftHandIndex1");
  // Vertex 0 as written: "0 0 0.3464430 9 0.2577620 ...".
  EXPECT_EQ(skin.influence_bone[0], 0);
  EXPECT_EQ(skin.influence_weight[0], 0.346443);
  EXPECT_EQ(skin.influence_bone[1], 9);
  EXPECT_EQ(skin.influence_weight[1], 0.257762);
  // The sample's writer glued each vertex index onto the weight before it ("0.3980495513" is
  // 0.398049 of vertex 5513, "2.55001e-0710" is 2.55001e-07 of vertex 10); the reader removes
  // the indices, and each vertex's weights then sum to one up to the printed six digits.
  const int v10 = skin.vertex_begin[10];
  EXPECT_EQ(skin.influence_bone[v10 + 4], 64);
  EXPECT_EQ(skin.influence_weight[v10 + 4], 2.55001e-07);
  EXPECT_EQ(skin.influence_weight[v10 + 5], 9.42195e-08);
  const int last = skin.vertex_begin[5513];
  EXPECT_EQ(skin.influence_weight[last], 0.398049);
  EXPECT_EQ(skin.influence_weight[last + 5], 0.00198076);  // a line's last weight has no suffix
  for (int i = 0; i < skin.NumVertices(); ++i) {
    double sum = 0;
    for (int k = skin.vertex_begin[i]; k < skin.vertex_begin[i + 1]; ++k)
      sum += skin.influence_weight[k];
    ASSERT_NEAR(sum, 1.0, 2e-6) << "vertex " << i;
  }
}

TEST(SkeletoolSkin, RemovesGluedVertexIndicesOnlyWhenEveryLineHasThem) {
  const Skeleton skeleton = SmallSkeleton();
  std::string glued =
      "Skeletool character skinning file V1.0\nbones:\nRoot Spine Arm\nvertex weights:\n";
  std::string spaced = glued;
  for (int i = 0; i < 12; ++i) {
    const std::string v = std::to_string(i);
    glued += v + " 0 0.25" + v + " 1 1.5e-05" + v + " 2 0.749985\n";
    spaced += v + " 0 0.25 1 1.5e-05 2 0.749985\n";
  }
  const Skin repaired = ParseSkeletoolSkin("glued.skin", glued, skeleton);
  ExpectSameSkin(repaired, ParseSkeletoolSkin("spaced.skin", spaced, skeleton));
  EXPECT_EQ(repaired.influence_weight[3 * 11 + 1], 1.5e-05);
  // A correctly spaced file whose weights happen to end with the index is read as written.
  const std::string coincidence = std::string(kSkin) + "3 0 0.33 1 0.33 2 0.34\n";
  const Skin as_written = ParseSkeletoolSkin("small.skin", coincidence, skeleton);
  EXPECT_EQ(as_written.influence_weight[6], 0.33);
  EXPECT_EQ(as_written.influence_weight[7], 0.33);
}

TEST(SkeletoolSkin, CrlfAndLfParseIdentically) {
  const std::string skeleton_path = testing::DdcPath("ddc.skeleton");
  const std::string path = testing::DdcPath("ddc.skin");
  DEEPCAP_REQUIRE_FILE(skeleton_path);
  DEEPCAP_REQUIRE_FILE(path);
  const Skeleton skeleton = ReadSkeletoolSkeleton(skeleton_path);
  std::string text = ReadFileToString(path);
  ASSERT_NE(text.find("\r\n"), std::string::npos);
  const Skin crlf = ParseSkeletoolSkin("crlf", text, skeleton);
  text.erase(std::remove(text.begin(), text.end(), '\r'), text.end());
  ExpectSameSkin(crlf, ParseSkeletoolSkin("lf", text, skeleton));
}

TEST(SkeletoolSkin, RoundTripIsExact) {
  const std::string dir = testing::TempDir("skeletool_skin");
  const Skeleton skeleton = SmallSkeleton();
  Skin skin = ParseSkeletoolSkin("small.skin", kSkin, skeleton);
  skin.influence_weight[1] = 1.0 / 3.0;
  skin.influence_weight[2] = 2.0 / 3.0;
  WriteSkeletoolSkin(dir + "/small.skin", skin);
  ExpectSameSkin(skin, ReadSkeletoolSkin(dir + "/small.skin", skeleton));

  const std::string skeleton_path = testing::DdcPath("ddc.skeleton");
  const std::string path = testing::DdcPath("ddc.skin");
  DEEPCAP_REQUIRE_FILE(skeleton_path);
  DEEPCAP_REQUIRE_FILE(path);
  const Skeleton ddc_skeleton = ReadSkeletoolSkeleton(skeleton_path);
  const Skin ddc = ReadSkeletoolSkin(path, ddc_skeleton);
  WriteSkeletoolSkin(dir + "/ddc.skin", ddc);
  ExpectSameSkin(ddc, ReadSkeletoolSkin(dir + "/ddc.skin", ddc_skeleton));
}

TEST(SkeletoolSkin, WrongHeader) {
  EXPECT_THAT(ParseError(Replace(kSkin, "skinning file V1.0", "skinning file V2.0")),
              AllOf(HasSubstr("small.skin:1:"),
                    HasSubstr("expected header 'Skeletool character skinning file V1.0'")));
  EXPECT_THAT(ParseError(Replace(kSkin, "bones:", "joints:")),
              AllOf(HasSubstr("small.skin:2:"), HasSubstr("'bones:'")));
  EXPECT_THAT(ParseError(Replace(kSkin, "vertex weights:", "weights:")),
              AllOf(HasSubstr("small.skin:4:"), HasSubstr("'vertex weights:'")));
}

TEST(SkeletoolSkin, TruncatedFile) {
  const std::string text = kSkin;
  EXPECT_THAT(ParseError(text.substr(0, text.find("vertex weights:"))),
              AllOf(HasSubstr("small.skin:4:"), HasSubstr("'vertex weights:'"),
                    HasSubstr("file ends early")));
  // Fewer vertices than the mesh has.
  EXPECT_THAT(ParseError(text.substr(0, text.find("2 2 0.5"))), HasSubstr("no error"));
  EXPECT_THAT(ParseError(text.substr(0, text.find("2 2 0.5")), 3),
              AllOf(HasSubstr("small.skin:6:"), HasSubstr("expected 3 vertex weight lines"),
                    HasSubstr("found '2'")));
}

TEST(SkeletoolSkin, BadNumber) {
  EXPECT_THAT(ParseError(Replace(kSkin, "2 0.75", "2 0,75")),
              AllOf(HasSubstr("small.skin:6:"), HasSubstr("skin weight"), HasSubstr("'0,75'")));
  EXPECT_THAT(ParseError(Replace(kSkin, "1 1 0.25", "1 b 0.25")),
              AllOf(HasSubstr("small.skin:6:"), HasSubstr("bone index (an integer)")));
}

// Issue 15: one malformed weight in a glued file (the DDC writer's) was reported at the first line
// with an exponent weight, not at its own line: the file was no longer recognised as glued.
TEST(SkeletoolSkin, MalformedWeightOfAGluedFileIsReportedAtItsLine) {
  std::string glued =
      "Skeletool character skinning file V1.0\nbones:\nRoot Spine Arm\nvertex weights:\n";
  for (int i = 0; i < 12; ++i) {
    const std::string v = std::to_string(i);
    glued += v + " 0 0.25" + v + " 1 1.5e-05" + v + " 2 0.749985\n";  // line 5 + i
  }
  const Skeleton skeleton = SmallSkeleton();
  EXPECT_NO_THROW(ParseSkeletoolSkin("glued.skin", glued, skeleton));
  EXPECT_THAT(ParseError(Replace(glued, "0.258", "0.2x8")),
              HasSubstr("small.skin:13: expected skin weight (a finite number) followed by the "
                        "vertex index 8, found '0.2x8'"));
  EXPECT_THAT(ParseError(Replace(glued, "0.258", "0.25")),
              HasSubstr("small.skin:13: expected skin weight (a number) followed by the vertex "
                        "index 8, as everywhere else in this file, found '0.25'"));
  EXPECT_THAT(ParseError(Replace(glued, "1.5e-059", "nan9")),
              HasSubstr("small.skin:14: expected skin weight (a finite number) followed by the "
                        "vertex index 9, found 'nan9'"));
  // The same in the shared DDC skin: vertex 995 is line 1000.
  const std::string skeleton_path = testing::DdcPath("ddc.skeleton");
  const std::string path = testing::DdcPath("ddc.skin");
  DEEPCAP_REQUIRE_FILE(skeleton_path);
  DEEPCAP_REQUIRE_FILE(path);
  const Skeleton ddc = ReadSkeletoolSkeleton(skeleton_path);
  const std::string text = ReadFileToString(path);
  for (const char* bad : {"0.3x5375995", "oops"}) {
    try {
      ParseSkeletoolSkin(
          "ddc.skin", Replace(text, "995 4 0.375375995", std::string("995 4 ") + bad), ddc, 5514);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), AllOf(HasSubstr("ddc.skin:1000: expected skin weight"),
                                  HasSubstr("found '" + std::string(bad) + "'")));
    }
  }
}

// Issue 15: a NaN weight in a spaced file was read as NaN.
TEST(SkeletoolSkin, RefusesNonFiniteWeights) {
  EXPECT_THAT(ParseError(Replace(kSkin, "2 0.75", "2 nan")),
              HasSubstr("small.skin:6: expected skin weight (a finite number), found 'nan'"));
  EXPECT_THAT(ParseError(Replace(kSkin, "0 0.2\n", "0 -inf\n")),
              HasSubstr("small.skin:7: expected skin weight (a finite number), found '-inf'"));
}

TEST(SkeletoolSkin, WrongCount) {
  EXPECT_THAT(ParseError(kSkin, 2),
              AllOf(HasSubstr("small.skin:7:"), HasSubstr("no more than 2 vertex weight lines")));
  EXPECT_THAT(ParseError(Replace(kSkin, "1 1 0.25 2 0.75", "1 1 0.25 2")),
              AllOf(HasSubstr("small.skin:6:"), HasSubstr("(boneIdx weight) pairs")));
  EXPECT_THAT(
      ParseError(Replace(kSkin, "1 1 0.25", "3 1 0.25")),
      AllOf(HasSubstr("small.skin:6:"), HasSubstr("expected vertex index 1"), HasSubstr("'3'")));
  EXPECT_THAT(
      ParseError(Replace(kSkin, "2 2 0.5", "2 3 0.5")),
      AllOf(HasSubstr("small.skin:7:"), HasSubstr("bone index in [0, 3)"), HasSubstr("'3'")));
}

TEST(SkeletoolSkin, UnknownBoneName) {
  EXPECT_THAT(ParseError(Replace(kSkin, "Root Spine Arm", "Root Spine Leg")),
              AllOf(HasSubstr("small.skin:3:"), HasSubstr("bone name"), HasSubstr("'Leg'")));
}

}  // namespace
}  // namespace deepcap
