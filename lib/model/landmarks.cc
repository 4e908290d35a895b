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

}  // namespace deepcap
