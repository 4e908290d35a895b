#include "model/landmarks.h"

namespace deepcap {

const std::array<const char*, kNumDeepCapLandmarks> kDeepCapLandmarkNames = {
    "head_top", "neck",  "r_shoulder", "r_elbow", "r_wrist", "l_shoulder", "l_elbow",
    "l_wrist",  "r_hip", "r_knee",     "r_ankle", "l_hip",   "l_knee",     "l_ankle",
    "pelvis",   "spine", "head",       "r_eye",   "l_eye",   "r_ear",      "l_ear"};

int LandmarkSet::Find(const std::string& name) const {
  for (size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::pair<int, int>> LeftRightPairs(const LandmarkSet& set) {
  std::vector<std::pair<int, int>> pairs;
  for (int m = 0; m < set.Size(); ++m) {
    const std::string& name = set.landmarks[m].name;
    if (name.rfind("l_", 0) != 0) continue;
    const int right = set.Find("r_" + name.substr(2));
    if (right >= 0) pairs.emplace_back(m, right);
  }
  return pairs;
}

}  // namespace deepcap
