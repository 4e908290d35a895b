// Pose augmentation for a training split: copies of a motion whose body DOFs carry a smooth,
// seeded random offset, so a network sees poses the capture never held (the DDC test motion's
// arms lie 30-40 mm from any training pose, against 16 mm between training poses themselves).
// Copy c (1-based) of motion index i becomes index c * N + i, N the motion's frame count.
//   dof_d(t) = clamp(dof_d(t) + amplitude * std_d * s_cd(t), lower_d, upper_d)
// std_d is the DOF's standard deviation over the selected frames (so DOFs the capture never moves
// stay put, and the test frames are not looked at), s_cd a sum of three sines of random phase and
// frequency in [min_frequency_hz, max_frequency_hz], scaled to unit RMS. Root-chain DOFs (the
// global translation, rotation and scale) are kept. On the DDC recipe two copies at 1.0 made
// PoseNet worse on the test motion (README, "Monocular capture"), so no shipped recipe uses it.
#pragma once

#include <cstdint>
#include <vector>

#include "model/motion.h"
#include "model/skeleton.h"

namespace deepcap {

struct PoseAugmentationOptions {
  int copies = 0;           // 0: off
  double amplitude = 0.75;  // in standard deviations of each DOF over the selected frames
  double min_frequency_hz = 0.1;
  double max_frequency_hz = 0.5;
  uint32_t seed = 1;
};

// Appends `options.copies` augmented copies of the whole `motion` (its fps must be positive) and
// returns the selection extended by the copies of `frames`. Throws Error on bad options.
std::vector<int> AugmentPoses(const Skeleton& skeleton, const PoseAugmentationOptions& options,
                              const std::vector<int>& frames, Motion* motion);

}  // namespace deepcap
