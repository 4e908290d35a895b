#include "eval/surface_metrics.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace deepcap {

SurfaceFrameMetrics SurfaceEvaluator::Evaluate(int frame, const Rig& rig, int input_camera,
                                               const std::vector<Eigen::Vector3i>& faces,
                                               const std::vector<Eigen::Vector3d>& vertices,
                                               const Eigen::Vector3d& translation,
                                               const std::vector<cv::Mat>& masks) {
  const int n = rig.Size();
  if (static_cast<int>(masks.size()) != n || input_camera < 0 || input_camera >= n) {
    throw Error("surface metrics: expected one mask per camera and an input camera in the rig");
  }
  const int num_vertices = static_cast<int>(vertices.size());
  for (const Eigen::Vector3i& f : faces) {
    if (f.minCoeff() < 0 || f.maxCoeff() >= num_vertices) {
      throw Error("surface metrics: frame " + std::to_string(frame) + ": a face indexes vertex " +
                  std::to_string(f.maxCoeff()) + " of " + std::to_string(num_vertices));
    }
  }
  moved_.resize(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) moved_[i] = vertices[i] + translation;
  SurfaceFrameMetrics m;
  m.frame = frame;
  double sum = 0.0, rest = 0.0;
  for (int c = 0; c < n; ++c) {
    ProjectPoints(rig.cameras[c], moved_, &projected_);
    rasterizer_.RenderCoverage(rig.cameras[c], faces, projected_, &coverage_);
    const double iou = MaskIoU(coverage_, masks[c]);
    m.iou_per_camera.push_back(iou);
    sum += iou;
    if (c != input_camera) rest += iou;
  }
  m.amv_iou = sum / n;
  m.rv_iou = n > 1 ? rest / (n - 1) : std::numeric_limits<double>::quiet_NaN();
  m.sv_iou = m.iou_per_camera[input_camera];
  return m;
}

SurfaceSummary SummarizeSurface(const std::vector<SurfaceFrameMetrics>& frames) {
  if (frames.empty()) throw Error("surface metrics: expected at least one frame");
  SurfaceSummary s;
  s.frames = static_cast<int>(frames.size());
  for (const SurfaceFrameMetrics& f : frames) {
    s.amv_iou += f.amv_iou;
    s.rv_iou += f.rv_iou;
    s.sv_iou += f.sv_iou;
  }
  s.amv_iou /= s.frames;
  s.rv_iou /= s.frames;
  s.sv_iou /= s.frames;
  return s;
}

}  // namespace deepcap
