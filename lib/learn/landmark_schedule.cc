#include "learn/landmark_schedule.h"

#include <algorithm>
#include <set>

#include "core/error.h"
#include "core/string_list.h"

namespace deepcap {

int LandmarkLevel(const std::string& name) {
  static const std::set<std::string> torso = {"pelvis",     "spine", "neck", "r_shoulder",
                                              "l_shoulder", "r_hip", "l_hip"};
  static const std::set<std::string> limbs = {"r_elbow", "l_elbow", "r_knee",
                                              "l_knee",  "head",    "head_top"};
  return torso.count(name) ? 0 : limbs.count(name) ? 1 : 2;
}

LandmarkSchedule::LandmarkSchedule(const LandmarkSet& landmarks, const std::vector<int>& starts)
    : starts_(starts) {
  if (starts.size() != static_cast<size_t>(kLandmarkLevels) || starts[0] != 0 ||
      !std::is_sorted(starts.begin(), starts.end()))
    throw Error("landmark schedule: expected 3 non-decreasing start iterations, the first 0");
  for (const Landmark& landmark : landmarks.landmarks)
    levels_.push_back(LandmarkLevel(landmark.name));
}

std::vector<int> LandmarkSchedule::ParseStarts(const std::string& text) {
  std::vector<int> starts;
  for (const std::string& item : SplitList(text)) {
    size_t used = 0;
    int value = -1;
    try {
      value = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || value < 0)
      throw Error("--landmark_schedule: expected 3 iterations like 0,1000,3000, found '" + text +
                  "'");
    starts.push_back(value);
  }
  if (starts.size() != static_cast<size_t>(kLandmarkLevels) || starts[0] != 0 ||
      !std::is_sorted(starts.begin(), starts.end()))
    throw Error("--landmark_schedule: expected 3 non-decreasing iterations starting at 0, found '" +
                text + "'");
  return starts;
}

std::vector<double> LandmarkSchedule::Weights(int iteration) const {
  std::vector<double> lambda(levels_.size());
  for (size_t m = 0; m < levels_.size(); ++m)
    lambda[m] = iteration >= starts_[levels_[m]] ? 1.0 : 0.0;
  return lambda;
}

}  // namespace deepcap
