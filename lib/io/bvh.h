// BVH motion capture: any channel order, converted to a Skeleton (per BVH joint a prismatic
// chain for position channels and a revolute chain in channel order) and a Motion in its DOFs.
// Root translations are DOFs in metres (weight 1000), rotations radians.
#pragma once

#include <string>
#include <vector>

#include "model/motion.h"
#include "model/skeleton.h"

namespace deepcap {

struct BvhOptions {
  // Millimetres per BVH unit; 0 guesses from the skeleton's height (CMU conversions use
  // 1/0.45 inch = 56.444 mm).
  double mm_per_unit = 0.0;
  // How many frame lines after the `Frames:` count are ignored (counted in
  // Bvh::extra_frame_lines); more is an Error naming the file, the first line past the count,
  // 'Frames: N' and the rows found. One by default: real exporters write one too many (assimp's
  // Boxing_Toes.bvh declares 3069 and has 3070; assimp also reads only the declared count).
  // Fewer lines than declared are always an error.
  int max_extra_frames = 1;
};

constexpr double kCmuMillimetresPerUnit = 25.4 / 0.45;

struct Bvh {
  Skeleton skeleton;
  Motion motion;
  double frame_time = 0.0;                   // seconds
  double mm_per_unit = 0.0;                  // the scale used
  std::vector<std::string> bvh_joint_names;  // including End Sites as "<parent>_End"
  std::vector<int> bvh_joint_last;           // per BVH joint, the last skeleton joint of its chain
  int extra_frame_lines = 0;                 // frame lines after the declared count, ignored
};

// Reads a BVH file; throws Error "FILE:LINE: expected ..." on malformed input (non-finite
// numbers included, and channel values whose DOF exceeds kMaxMotionDofValue, see
// skeletool_motion.h).
Bvh ReadBvh(const std::string& path, const BvhOptions& options = {});

// The unit (mm per BVH unit) that makes a rest skeleton whose bounding box is
// `rest_height_units` tall closest in ratio to a 1.7 m person, among metres (1000), CMU units
// (kCmuMillimetresPerUnit), centimetres (10) and millimetres (1). Inches are not a candidate:
// their heights overlap CMU's.
double GuessBvhMillimetresPerUnit(double rest_height_units);

}  // namespace deepcap
