// What a frame's losses compare the model with: per camera, 2D detections of the character's
// landmarks (in the order of Character::landmarks) and, for the silhouette, a distance field of
// the foreground mask.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/camera.h"
#include "render/distance_transform.h"

namespace deepcap {

// Detections below this confidence count as missing (the paper's 0.4).
constexpr double kMinKeypointConfidence = 0.4;

struct FrameObservations {
  // keypoints[c][m] = (x px, y px, confidence) of landmark m in camera c; confidence 0 = missing.
  std::vector<std::vector<Eigen::Vector3d>> keypoints;
  // One per camera when silhouettes are used (empty otherwise).
  std::vector<DistanceField> distance_fields;
  // Per camera, the mask's contour pixels (foreground pixels with a background 4-neighbour), for
  // the data-to-model silhouette term; empty when that term is off.
  std::vector<std::vector<Eigen::Vector2d>> contours;
};

// Foreground pixels of `mask` (CV_8U, non-zero = foreground) with a background 4-neighbour.
std::vector<Eigen::Vector2d> MaskContourPixels(const cv::Mat& mask);

// The confidence the losses use: 0 below kMinKeypointConfidence.
inline double EffectiveConfidence(double confidence) {
  return confidence < kMinKeypointConfidence ? 0.0 : confidence;
}

}  // namespace deepcap
