// The 21 DeepCap landmarks (17 body joints in MPI-INF-3DHP order, then 4 face landmarks), each
// attached to a joint or a marker with an offset in that joint's frame (mm).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/rigid_transform.h"
#include "model/skeleton.h"

namespace deepcap {

constexpr int kNumDeepCapLandmarks = 21;
extern const std::array<const char*, kNumDeepCapLandmarks> kDeepCapLandmarkNames;

struct Landmark {
  std::string name;
  int joint = -1;   // the joint it moves with
  int marker = -1;  // when attached to a marker (its position is the base), else -1
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // in the joint's frame, mm
  int openpose_index = -1;                           // BODY_25 index or -1
  bool in_eval14 = false;                            // in the 14-joint evaluation set
};

struct LandmarkSet {
  std::vector<Landmark> landmarks;

  int Size() const { return static_cast<int>(landmarks.size()); }
  int Find(const std::string& name) const;
};

// The left/right pairs a detector may confuse: (index of "l_X", index of "r_X") for every "l_X"
// with an "r_X", in the order of the left landmarks.
std::vector<std::pair<int, int>> LeftRightPairs(const LandmarkSet& set);

// Landmark position from the posed joints.
template <typename T>
Vector3<T> LandmarkPosition(const Skeleton& skeleton, const Landmark& landmark,
                            const std::vector<RigidTransform<T>>& world_from_joint) {
  Eigen::Vector3d local = landmark.offset;
  if (landmark.marker >= 0) local += skeleton.markers[landmark.marker].offset;
  return world_from_joint[landmark.joint] * local.cast<T>();
}

template <typename T>
void LandmarkPositions(const Skeleton& skeleton, const LandmarkSet& set,
                       const std::vector<RigidTransform<T>>& world_from_joint,
                       std::vector<Vector3<T>>* landmarks_in_world) {
  landmarks_in_world->resize(set.landmarks.size());
  for (size_t m = 0; m < set.landmarks.size(); ++m)
    (*landmarks_in_world)[m] = LandmarkPosition(skeleton, set.landmarks[m], world_from_joint);
}

}  // namespace deepcap
