// Sanity checks of training labels from MVBL residuals: per camera and frame, flags detections
// whose reprojection error against the fitted pose is an outlier, left/right swaps (the pair
// fits far better swapped), missing persons (no detection although the fitted body is in view),
// masks that disagree with the fitted model (IoU below a threshold), and cameras whose
// calibration is off (a consistent reprojection bias over all their detections).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "model/camera.h"
#include "model/character.h"

namespace deepcap {

struct LabelCheckOptions {
  double outlier_px = 25.0;          // reprojection error of a detection flagged as an outlier
  double swap_gain = 0.5;            // swapped pair error below this fraction of the unswapped one
  double mask_min_iou = 80.0;        // % between the mask and the fitted model's silhouette
  double calibration_bias_px = 6.0;  // |median reprojection residual| of a camera over all frames
};

struct CameraFrameLabels {
  // Per camera and frame of the check (in the order given).
  std::vector<int> outlier_landmarks;              // landmark indices
  std::vector<std::pair<int, int>> swapped_pairs;  // (left, right) landmark indices
  bool missing_person = false;
  double mask_iou = -1;  // -1 when no mask
  bool mask_disagrees = false;
};

struct LabelReport {
  std::vector<int> frames;
  std::vector<std::string> cameras;
  std::vector<std::vector<CameraFrameLabels>> items;  // [camera][frame]
  std::vector<Eigen::Vector2d> camera_bias_px;        // median residual per camera
  std::vector<bool> camera_miscalibrated;
};

struct LabelCheckFrame {
  int frame = 0;
  std::vector<std::vector<Eigen::Vector3d>> keypoints;  // [camera][landmark] (x, y, confidence)
  std::vector<Eigen::Vector3d> landmarks_in_world;      // fitted
  std::vector<Eigen::Vector3d> vertices_in_world;       // fitted surface
  std::vector<cv::Mat> masks;                           // [camera], may be empty
};

// Fits each frame's detections with MVBL's pose stage (frame by frame, each from the last) and
// fills landmarks_in_world and vertices_in_world (the skinned template) for CheckLabels.
void FitLabelCheckFrames(const Character& character, const Rig& rig,
                         std::vector<LabelCheckFrame>* frames);

LabelReport CheckLabels(const Character& character, const Rig& rig,
                        const std::vector<LabelCheckFrame>& frames,
                        const LabelCheckOptions& options);

}  // namespace deepcap
