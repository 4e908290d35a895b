// The paper's hierarchical landmark weighting lambda_m (Sec. 3.2): the torso's landmarks first,
// the limbs' added as training proceeds, the extremities' last. Levels follow the landmark names
// of datasets/characters (the same vocabulary for every character):
//   0 torso: pelvis, spine, neck, shoulders, hips;
//   1 limbs and head: elbows, knees, head, head_top;
//   2 extremities: wrists, ankles, eyes, ears, and any name not listed here.
// (Bone lengths along the skeleton do not separate these: the legs are shorter than the chain
// from the pelvis to the elbows.)
#pragma once

#include <string>
#include <vector>

#include "model/landmarks.h"

namespace deepcap {

constexpr int kLandmarkLevels = 3;

// The level of a landmark name.
int LandmarkLevel(const std::string& name);

class LandmarkSchedule {
 public:
  // `starts[l]`: the iteration from which level l counts (non-decreasing, starts[0] = 0).
  LandmarkSchedule(const LandmarkSet& landmarks, const std::vector<int>& starts);
  // "0,1000,3000" (one iteration per level); Error naming the text otherwise.
  static std::vector<int> ParseStarts(const std::string& text);

  int Level(int landmark) const { return levels_[landmark]; }
  // lambda_m at `iteration`: 1 for the levels that have started, 0 for the others.
  std::vector<double> Weights(int iteration) const;
  const std::vector<int>& starts() const { return starts_; }

 private:
  std::vector<int> starts_;
  std::vector<int> levels_;
};

}  // namespace deepcap
