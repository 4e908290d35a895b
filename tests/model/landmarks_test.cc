#include "model/landmarks.h"

#include <gtest/gtest.h>

namespace deepcap {
namespace {

LandmarkSet Named(const std::vector<std::string>& names) {
  LandmarkSet set;
  for (const std::string& name : names) set.landmarks.push_back({name});
  return set;
}

using Pairs = std::vector<std::pair<int, int>>;

TEST(LeftRightPairs, PairsEachLeftWithItsRight) {
  // Right before left, as in the DeepCap order: pairs follow the left landmarks.
  EXPECT_EQ(LeftRightPairs(Named({"neck", "r_wrist", "r_knee", "l_knee", "l_wrist"})),
            (Pairs{{3, 2}, {4, 1}}));
}

TEST(LeftRightPairs, SkipsUnmatchedAndLookalikeNames) {
  EXPECT_EQ(LeftRightPairs(Named({"l_eye", "r_ear", "lower_l_x", "r_x", "pelvis"})), Pairs{});
  EXPECT_EQ(LeftRightPairs(LandmarkSet()), Pairs{});
}

TEST(LeftRightPairs, TheDeepCapSetHasEightPairs) {
  LandmarkSet set;
  for (const char* name : kDeepCapLandmarkNames) set.landmarks.push_back({name});
  const Pairs pairs = LeftRightPairs(set);
  ASSERT_EQ(pairs.size(), 8u);  // shoulder, elbow, wrist, hip, knee, ankle, eye, ear
  for (const auto& [l, r] : pairs)
    EXPECT_EQ(set.landmarks[l].name.substr(2), set.landmarks[r].name.substr(2));
  EXPECT_EQ(pairs.front(), (std::pair<int, int>{5, 2}));  // l_shoulder, r_shoulder
}

}  // namespace
}  // namespace deepcap
