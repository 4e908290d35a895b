// What a frame's (or a training sample's) losses compare the model with: per camera, 2D
// detections of the character's landmarks (in the order of Character::landmarks), the distance
// field of the foreground mask and its contour pixels, and the frame the model is posed in.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/rigid_transform.h"
#include "model/camera.h"
#include "render/distance_transform.h"
#include "render/mask_contour.h"

namespace deepcap {

// Detections below this confidence count as missing (the paper's 0.4).
constexpr double kMinKeypointConfidence = 0.4;

struct FrameObservations {
  // keypoints[c][m] = (x px, y px, confidence) of landmark m in camera c; confidence 0 = missing.
  std::vector<std::vector<Eigen::Vector3d>> keypoints;
  // One per camera when silhouettes are used (empty otherwise).
  std::vector<DistanceField> distance_fields;
  // Per camera, the mask's contour pixels (MaskContourPixels), for the data-to-model silhouette
  // term; empty when that term is off.
  std::vector<std::vector<Eigen::Vector2d>> contours;
  // The model is posed as world_from_model * (posed model) + t: identity in MVBL; in training
  // R_c'^T of the sample's input camera c' (PoseNet's root rotation is relative to c', Eq. 3),
  // as ModelFrameOfCamera builds it.
  RigidTransformd world_from_model;
  // Which frame and input camera these are, for error messages (-1: not known / none).
  int frame = -1;
  int input_camera = -1;
  // What reading found degenerate in this frame, for reports (solve/frame_observations_io.h:
  // "empty_mask:cam03", "invalid_keypoint:cam02/landmark 5"); the losses do not read it.
  std::vector<std::string> warnings;
};

// world_from_model for a root rotation relative to `camera`: R_c^T followed by a half turn about
// the camera's x axis, so the model frame is the camera's with y up (against the image's y) and z
// towards the camera: the rest pose then stands upright facing the camera, a sensible start for
// a network whose root-rotation output starts at the rest pose. No translation.
inline RigidTransformd ModelFrameOfCamera(const Camera& camera) {
  RigidTransformd world_from_model;
  world_from_model.rotation =
      camera.cam_from_world.rotation.transpose() * Eigen::Vector3d(1, -1, -1).asDiagonal();
  return world_from_model;
}

// The confidence the losses use: 0 below kMinKeypointConfidence.
inline double EffectiveConfidence(double confidence) {
  return confidence < kMinKeypointConfidence ? 0.0 : confidence;
}

}  // namespace deepcap
