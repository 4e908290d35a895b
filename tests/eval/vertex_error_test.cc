#include "eval/vertex_error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "core/error.h"
#include "io/character_io.h"
#include "test_data.h"

namespace deepcap {
namespace {

using Frames = std::vector<std::vector<Eigen::Vector3d>>;
using ::testing::HasSubstr;

// An offset of length e (1..20 mm); 5, 10, 15 and 20 spread over two or three axes (3-4-5
// triangles), the rest along one axis. Every coordinate and length is exact in double.
Eigen::Vector3d Offset(int e) {
  switch (e) {
    case 5:
      return {3, 4, 0};
    case 10:
      return {0, 6, 8};
    case 15:
      return {9, 0, -12};
    case 20:
      return {-12, 16, 0};
    default:
      return Eigen::Vector3d::Unit(e % 3) * (e % 2 ? e : -e);
  }
}

// Two frames of ten vertices; vertex v is off by v + 1 mm in frame 0 and by v + 11 in frame 1.
void TwentyErrors(Frames* predicted, Frames* truth) {
  for (int f = 0; f < 2; ++f) {
    truth->emplace_back();
    predicted->emplace_back();
    for (int v = 0; v < 10; ++v) {
      truth->back().emplace_back(100 + v, -50 + 3 * f, 7 * f);
      predicted->back().push_back(truth->back().back() + Offset(v + 1 + 10 * f));
    }
  }
}

TEST(VertexError, NearestRankFiguresByHand) {
  Frames predicted, truth;
  TwentyErrors(&predicted, &truth);
  // Errors 1..20 mm: mean 10.5; nearest rank: median e_ceil(10) = 10, p95 e_ceil(19) = 19 (an
  // interpolating definition would give 10.5 and 19.05), max 20.
  const VertexErrorSummary s = SummariseVertexErrors(predicted, truth, {9, 0});
  EXPECT_EQ(s.frames, 2);
  EXPECT_EQ(s.vertices, 10);
  EXPECT_DOUBLE_EQ(s.mean_mm, 10.5);
  EXPECT_DOUBLE_EQ(s.median_mm, 10.0);
  EXPECT_DOUBLE_EQ(s.p95_mm, 19.0);
  EXPECT_DOUBLE_EQ(s.max_mm, 20.0);
  // Hand vertices 0 and 9: errors 1, 10 (frame 0) and 11, 20 (frame 1): mean 10.5, median
  // e_2 = 10, p95 e_ceil(3.8) = e_4 = 20.
  EXPECT_EQ(s.hand_vertices, 2);
  EXPECT_DOUBLE_EQ(s.hand_mean_mm, 10.5);
  EXPECT_DOUBLE_EQ(s.hand_median_mm, 10.0);
  EXPECT_DOUBLE_EQ(s.hand_p95_mm, 20.0);
  EXPECT_DOUBLE_EQ(s.hand_max_mm, 20.0);
  // Duplicates count once.
  EXPECT_DOUBLE_EQ(SummariseVertexErrors(predicted, truth, {0, 9, 9, 0}).hand_mean_mm, 10.5);
}

TEST(VertexError, NoAlignmentAndNoHands) {
  // One frame, three vertices all moved by (30, 0, 40): 50 mm each, nothing aligned away.
  Frames truth = {{{0, 0, 0}, {100, 20, -5}, {-7, 1700, 3}}}, predicted = truth;
  for (auto& v : predicted[0]) v += Eigen::Vector3d(30, 0, 40);
  const VertexErrorSummary s = SummariseVertexErrors(predicted, truth, {});
  EXPECT_DOUBLE_EQ(s.mean_mm, 50.0);
  EXPECT_DOUBLE_EQ(s.median_mm, 50.0);
  EXPECT_DOUBLE_EQ(s.p95_mm, 50.0);
  EXPECT_DOUBLE_EQ(s.max_mm, 50.0);
  EXPECT_EQ(s.hand_vertices, 0);
  EXPECT_TRUE(std::isnan(s.hand_mean_mm));
  EXPECT_TRUE(std::isnan(s.hand_p95_mm));
}

TEST(VertexError, NearestRankPercentileOfFew) {
  std::vector<double> one = {4};
  EXPECT_DOUBLE_EQ(NearestRankPercentile(&one, 95), 4);
  std::vector<double> four = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(NearestRankPercentile(&four, 50), 2);   // the lower middle
  EXPECT_DOUBLE_EQ(NearestRankPercentile(&four, 75), 3);   // ceil(3) = 3
  EXPECT_DOUBLE_EQ(NearestRankPercentile(&four, 76), 4);   // ceil(3.04) = 4
  EXPECT_DOUBLE_EQ(NearestRankPercentile(&four, 100), 4);  // the max
  std::vector<double> none;
  EXPECT_TRUE(std::isnan(NearestRankPercentile(&none, 50)));
  EXPECT_THROW(NearestRankPercentile(&four, 0), Error);
}

TEST(VertexError, MismatchesAreErrors) {
  Frames predicted, truth;
  TwentyErrors(&predicted, &truth);
  // One frame fewer in the truth.
  Frames short_truth(truth.begin(), truth.begin() + 1);
  try {
    SummariseVertexErrors(predicted, short_truth, {});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("2 predicted and 1 true frames"));
  }
  // A vertex missing from frame 1's prediction.
  Frames fewer = predicted;
  fewer[1].pop_back();
  try {
    SummariseVertexErrors(fewer, truth, {});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("frame 1"));
    EXPECT_THAT(e.what(), HasSubstr("found 9 and 10"));
  }
  EXPECT_THROW(SummariseVertexErrors(predicted, truth, {10}), Error);  // hand index out of range
  EXPECT_THROW(SummariseVertexErrors(predicted, truth, {-1}), Error);
  EXPECT_THROW(SummariseVertexErrors({}, {}, {}), Error);
  Frames nan = predicted;
  nan[0][3].y() = std::nan("");
  EXPECT_THROW(SummariseVertexErrors(nan, truth, {}), Error);
  Frames far = predicted;
  far[1][2].x() = -1e308;  // finite, but its distance is not
  EXPECT_THROW(SummariseVertexErrors(far, truth, {}), Error);
}

// root -> spine -> l_wrist -> finger, and spine -> arm; one vertex on each joint.
Character SmallCharacter(const std::string& wrist_name) {
  Character c;
  const char* names[] = {"root", "spine", "", "finger", "arm"};
  const int parents[] = {-1, 0, 1, 2, 1};
  for (int j = 0; j < 5; ++j) {
    Joint joint;
    joint.name = j == 2 ? wrist_name : names[j];
    joint.parent = parents[j];
    c.skeleton.joints.push_back(joint);
  }
  for (int b = 0; b < 5; ++b) {
    c.skin.bone_names.push_back(c.skeleton.joints[b].name);
    c.skin.bone_joint.push_back(b);
  }
  c.skin.AddVertex({{0, 1.0}});
  c.skin.AddVertex({{1, 0.6}, {2, 0.4}});  // dominated by the spine
  c.skin.AddVertex({{1, 0.4}, {2, 0.6}});  // by the wrist
  c.skin.AddVertex({{3, 1.0}});            // below the wrist
  c.skin.AddVertex({{4, 0.7}, {3, 0.3}});  // the arm
  c.skin.AddVertex({});                    // no influence
  return c;
}

TEST(VertexError, HandVerticesAreAtOrBelowAWrist) {
  EXPECT_EQ(HandVertices(SmallCharacter("L_Wrist")), (std::vector<int>{2, 3}));
  EXPECT_EQ(HandVertices(SmallCharacter("mixamorig:LeftHand")), (std::vector<int>{2, 3}));
  EXPECT_TRUE(HandVertices(SmallCharacter("elbow")).empty());  // no hand joint: no hand vertices
}

TEST(VertexError, DdcHandVertices) {
  const std::string path = testing::DdcPath("ddc.character");
  DEEPCAP_REQUIRE_FILE(path);
  const Character character = LoadCharacter(path);
  const std::vector<int> hands = HandVertices(character);
  // Every hand vertex is dominated by a LeftHand*/RightHand* joint (the wrist rotations, the hand
  // scale, the fingers), none by the forearm.
  std::map<std::string, int> sides;
  for (int v : hands) {
    int dominant = -1;
    double weight = -1;
    for (int i = character.skin.vertex_begin[v]; i < character.skin.vertex_begin[v + 1]; ++i) {
      if (character.skin.influence_weight[i] > weight) {
        weight = character.skin.influence_weight[i];
        dominant = character.skin.influence_bone[i];
      }
    }
    const std::string name = character.skeleton.joints[character.skin.bone_joint[dominant]].name;
    ASSERT_TRUE(name.rfind("LeftHand", 0) == 0 || name.rfind("RightHand", 0) == 0) << name;
    ++sides[name.rfind("LeftHand", 0) == 0 ? "left" : "right"];
  }
  EXPECT_GT(sides["left"], 100);
  EXPECT_GT(sides["right"], 100);
  // The character's own hand segmentation (labels 1 and 2) agrees.
  const std::string segmentation = testing::DdcPath("hand_segmentation.txt");
  DEEPCAP_REQUIRE_FILE(segmentation);
  std::ifstream in(segmentation);
  std::set<int> labelled;
  int label = 0;
  for (int v = 0; in >> label; ++v) {
    if (label != 0) labelled.insert(v);
  }
  int shared = 0;
  for (int v : hands) shared += labelled.count(v);
  // 359 of the 374: every hand vertex is labelled, and the labels reach a little further up.
  EXPECT_EQ(shared, static_cast<int>(hands.size()));
  EXPECT_GE(hands.size(), 0.95 * labelled.size());
}

}  // namespace
}  // namespace deepcap
