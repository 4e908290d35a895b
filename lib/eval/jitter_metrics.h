// Jitter of a predicted surface over time: the acceleration error (the field's "Accel", as in
// HMMR/VIBE, here per vertex), mean over vertices and frames of
//   || a_pred - a_gt ||,  a(f) = x(f - 1) - 2 x(f) + x(f + 1)
// in world mm per frame^2, over every frame whose neighbours are both present at the sequence's
// frame step, and the mean || a_pred || (the jitter itself; the ground truth's own acceleration
// is the floor of a true motion).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace deepcap {

struct AccelerationSummary {
  int frames = 0;              // frames with both neighbours
  double error_mm = 0;         // mean || a_pred - a_gt || (NaN without frames)
  double predicted_mm = 0;     // mean || a_pred ||
  double ground_truth_mm = 0;  // mean || a_gt ||
};

// frame_ids ascending, one entry of `predicted` and `ground_truth` (the same vertex count) per
// id; `step` the sequence's frame step (neighbours are id -+ step). Throws Error on bad layout.
AccelerationSummary EvaluateAcceleration(
    const std::vector<int>& frame_ids, const std::vector<std::vector<Eigen::Vector3d>>& predicted,
    const std::vector<std::vector<Eigen::Vector3d>>& ground_truth, int step);

}  // namespace deepcap
