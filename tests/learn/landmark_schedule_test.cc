#include "learn/landmark_schedule.h"

#include <gtest/gtest.h>

#include <map>

#include "core/error.h"
#include "io/character_io.h"
#include "test_data.h"

namespace deepcap {
namespace {

TEST(LandmarkSchedule, DdcTorsoFirstThenLimbsThenExtremities) {
  if (!std::filesystem::exists(testing::DdcPath("ddc.character")))
    GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const Character character = LoadCharacter(testing::DdcPath("ddc.character"));
  const LandmarkSchedule schedule(character.landmarks, {0, 100, 300});
  std::map<std::string, int> level;
  for (int m = 0; m < character.landmarks.Size(); ++m)
    level[character.landmarks.landmarks[m].name] = schedule.Level(m);
  for (const char* torso : {"pelvis", "spine", "r_hip", "l_hip", "neck"})
    EXPECT_EQ(level[torso], 0) << torso;
  for (const char* limb : {"r_elbow", "l_elbow", "r_knee", "l_knee"})
    EXPECT_EQ(level[limb], 1) << limb;
  for (const char* end : {"r_wrist", "l_wrist", "r_ankle", "l_ankle", "r_eye"})
    EXPECT_EQ(level[end], 2) << end;
  EXPECT_EQ(LandmarkLevel("tail_tip"), 2);  // unknown names come last
  const std::vector<double> early = schedule.Weights(50), late = schedule.Weights(300);
  for (int m = 0; m < character.landmarks.Size(); ++m) {
    EXPECT_EQ(early[m], schedule.Level(m) == 0 ? 1.0 : 0.0);
    EXPECT_EQ(late[m], 1.0);
  }
}

TEST(LandmarkSchedule, ParsesAndRejectsStarts) {
  EXPECT_EQ(LandmarkSchedule::ParseStarts("0,1000,3000"), (std::vector<int>{0, 1000, 3000}));
  for (const char* bad : {"", "0,1000", "5,6,7", "0,300,200", "0,x,3", "0,-1,2", "0,1,2,3"})
    EXPECT_THROW(LandmarkSchedule::ParseStarts(bad), Error) << bad;
  EXPECT_THROW(LandmarkSchedule(LandmarkSet(), {0, 5}), Error);
}

}  // namespace
}  // namespace deepcap
