// Silhouette IoU of a reconstructed surface against the dataset's foreground masks
// (DESIGN.md §5): AMVIoU over all views, RVIoU over all views but the input one, SVIoU on the
// input view.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "render/mask_iou.h"  // MaskIoU, the per-camera measure
#include "model/camera.h"
#include "render/rasterizer.h"

namespace deepcap {

struct SurfaceFrameMetrics {
  int frame = 0;
  std::vector<double> iou_per_camera;  // %, rig order
  double amv_iou = 0;                  // mean over all cameras
  double rv_iou = 0;                   // mean over all but the input camera (NaN with one camera)
  double sv_iou = 0;                   // the input camera
};

class SurfaceEvaluator {
 public:
  // Moves `vertices_in_world` by `translation` (the ground-truth global translation: the gt root
  // minus the predicted root, so only the shape is judged, not the global position, which GLE
  // measures), rasterises them with `faces` in every camera of `rig` and compares with
  // `masks[c]` (CV_8U, the camera's size). `input_camera` indexes the rig.
  SurfaceFrameMetrics Evaluate(int frame, const Rig& rig, int input_camera,
                               const std::vector<Eigen::Vector3i>& faces,
                               const std::vector<Eigen::Vector3d>& vertices_in_world,
                               const Eigen::Vector3d& translation,
                               const std::vector<cv::Mat>& masks);

 private:
  Rasterizer rasterizer_;
  std::vector<Eigen::Vector3d> moved_;
  std::vector<Eigen::Vector2d> projected_;
  cv::Mat coverage_;
};

struct SurfaceSummary {
  int frames = 0;
  double amv_iou = 0, rv_iou = 0, sv_iou = 0;  // means over frames (rv NaN with one camera)
};
// Throws Error for no frames.
SurfaceSummary SummarizeSurface(const std::vector<SurfaceFrameMetrics>& frames);

}  // namespace deepcap
