#include "solve/label_check.h"

#include <algorithm>

#include <memory>

#include "losses/observations.h"
#include "model/landmarks.h"
#include "render/mask_iou.h"
#include "render/rasterizer.h"
#include "solve/mvbl.h"

namespace deepcap {

void FitLabelCheckFrames(const Character& character, const Rig& rig,
                         std::vector<LabelCheckFrame>* frames) {
  MvblOptions options;
  options.deformation_stage = false;
  MvblSolver solver(character, nullptr, rig, options);
  std::unique_ptr<MvblFrameResult> previous;
  for (LabelCheckFrame& frame : *frames) {
    FrameObservations observations;
    observations.keypoints = frame.keypoints;
    const MvblFrameResult result = solver.SolveFrame(observations, previous.get());
    frame.landmarks_in_world = solver.Landmarks(result);
    frame.vertices_in_world = solver.Surface(result);
    previous = std::make_unique<MvblFrameResult>(result);
  }
}

LabelReport CheckLabels(const Character& character, const Rig& rig,
                        const std::vector<LabelCheckFrame>& frames,
                        const LabelCheckOptions& options) {
  LabelReport report;
  const int cameras = rig.Size(), num_landmarks = character.landmarks.Size();
  for (const Camera& camera : rig.cameras) report.cameras.push_back(camera.name);
  report.items.assign(cameras, std::vector<CameraFrameLabels>(frames.size()));
  report.camera_bias_px.assign(cameras, Eigen::Vector2d::Zero());
  report.camera_miscalibrated.assign(cameras, false);
  const std::vector<std::pair<int, int>> pairs = LeftRightPairs(character.landmarks);
  Rasterizer rasterizer;
  for (int c = 0; c < cameras; ++c) {
    const Camera& camera = rig.cameras[c];
    std::vector<Eigen::Vector2d> residuals;  // for the camera's bias
    for (size_t f = 0; f < frames.size(); ++f) {
      const LabelCheckFrame& frame = frames[f];
      CameraFrameLabels& item = report.items[c][f];
      std::vector<Eigen::Vector2d> model(num_landmarks);
      bool in_view = false;
      for (int m = 0; m < num_landmarks; ++m) {
        model[m] = camera.Project(frame.landmarks_in_world[m]);
        in_view |= model[m].x() >= 0 && model[m].y() >= 0 && model[m].x() < camera.width &&
                   model[m].y() < camera.height;
      }
      const std::vector<Eigen::Vector3d>& detections = frame.keypoints[c];
      auto detected = [&](int m) { return EffectiveConfidence(detections[m][2]) > 0; };
      auto error = [&](int detection, int landmark) {
        return (detections[detection].head<2>() - model[landmark]).norm();
      };
      int count = 0;
      for (int m = 0; m < num_landmarks; ++m) count += detected(m);
      item.missing_person = in_view && count == 0;
      // Swaps first: a swapped pair is not also reported as two outliers.
      std::vector<bool> explained(num_landmarks, false);
      for (const auto& [l, r] : pairs) {
        if (!detected(l) || !detected(r)) continue;
        const double straight = error(l, l) + error(r, r), swapped = error(l, r) + error(r, l);
        if (straight > options.outlier_px && swapped < options.swap_gain * straight) {
          item.swapped_pairs.emplace_back(l, r);
          explained[l] = explained[r] = true;
        }
      }
      for (int m = 0; m < num_landmarks; ++m) {
        if (!detected(m) || explained[m]) continue;
        const Eigen::Vector2d residual = detections[m].head<2>() - model[m];
        residuals.push_back(residual);
        if (residual.norm() > options.outlier_px) item.outlier_landmarks.push_back(m);
      }
      if (c < static_cast<int>(frame.masks.size()) && !frame.masks[c].empty()) {
        std::vector<Eigen::Vector2d> projected;
        ProjectPoints(camera, frame.vertices_in_world, &projected);
        cv::Mat coverage;
        rasterizer.RenderCoverage(camera, character.mesh.faces, projected, &coverage);
        item.mask_iou = MaskIoU(coverage, frame.masks[c] > 127);
        item.mask_disagrees = item.mask_iou < options.mask_min_iou;
      }
    }
    // The median residual: robust to the few outliers, consistent for a camera that is off.
    Eigen::Vector2d median = Eigen::Vector2d::Zero();
    for (int axis = 0; axis < 2 && !residuals.empty(); ++axis) {
      std::vector<double> values;
      for (const Eigen::Vector2d& r : residuals) values.push_back(r[axis]);
      std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
      median[axis] = values[values.size() / 2];
    }
    report.camera_bias_px[c] = median;
    report.camera_miscalibrated[c] = median.norm() > options.calibration_bias_px;
  }
  for (const LabelCheckFrame& frame : frames) report.frames.push_back(frame.frame);
  return report;
}

}  // namespace deepcap
