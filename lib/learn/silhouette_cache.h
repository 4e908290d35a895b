// DefNet's silhouette supervision at a reduced resolution. L_sil needs the distance field of
// every training camera's mask for each sample; at full resolution (DDC: 1285 x 940, 14 cameras,
// 800 frames) those fields would take ~180 GB, and computing them per sample ~170 ms. The
// network sees a 128 px crop, so the masks are kept at `scale` (0.25: the person ~190 px tall,
// the crop's scale) as PNG bytes in memory, the cameras are scaled to match, and each sample's
// fields are computed from the small masks (~1 ms a camera). Residuals are then in scaled pixels;
// the trainer divides the silhouette and keypoint-graph weights by scale^2 so the energy stays in
// full-resolution pixels^2, as in MVBL.
// Pixel centres map as x' = s (x + 1/2) - 1/2 (a low-resolution pixel covers 1/s full pixels),
// so the scaled cameras cast the same rays through corresponding pixels.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <ostream>
#include <vector>

#include "io/sequence.h"
#include "model/camera.h"

namespace deepcap {

// `camera` for images resampled by `scale` (0 < scale <= 1).
Camera CameraAtScale(const Camera& camera, double scale);
Rig RigAtScale(const Rig& rig, double scale);
// A detection (x px, y px, confidence) in the resampled image; the confidence is kept.
Eigen::Vector3d DetectionAtScale(const Eigen::Vector3d& detection, double scale);
// `mask` (CV_8U, non-zero = foreground) resampled by area to the scaled camera's size and
// thresholded at half coverage (0 or 255).
cv::Mat MaskAtScale(const cv::Mat& mask, const Camera& scaled_camera);

class SilhouetteCache final {
 public:
  // The masks of `frames` (sequence frame numbers) in every camera of the sequence's rig,
  // resampled by `scale`; an Error names a missing or unreadable mask. Progress with ETA.
  SilhouetteCache(const Sequence& sequence, const std::vector<int>& frames, double scale,
                  std::ostream& progress);

  double scale() const { return scale_; }
  const Rig& rig() const { return rig_; }  // the sequence's rig at `scale`
  int NumFrames() const { return frames_; }
  // The resampled mask of frames[frame_index] in camera `camera` (CV_8U, 0 or 255).
  cv::Mat Mask(int frame_index, int camera) const;

 private:
  double scale_ = 1;
  Rig rig_;
  int frames_ = 0;
  std::vector<std::vector<unsigned char>> png_;  // frame-major
};

}  // namespace deepcap
