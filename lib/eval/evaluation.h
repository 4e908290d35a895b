// The evaluation harness behind `deepcap eval`: a prediction folder against a sequence's ground
// truth with the protocol of DESIGN.md §5 (poses every 10th frame, surfaces every 100th).
//
// A prediction folder holds landmarks3d.json (io/points_json.h, world mm; the 17 evaluation
// landmarks on every pose and surface frame) and, for surface metrics, either meshes.meshes
// (Skeletool meshes with the sequence character's vertex order) or one <frame:06d>.ply/.obj per
// frame. Without any meshes the surface metrics are absent (null), never invented.
//
// With the sequence's true meshes (gt/meshes.meshes), the jitter (eval/jitter_metrics.h) and the
// per-vertex error (eval/vertex_error.h: world mm, no alignment; hand vertices by the character's
// skeleton) use every sequence frame that has both a predicted and a true mesh, not only every
// surface_every-th (they are just distances; surface_every = 0 still turns all surface metrics
// off). The vertex error needs the predicted meshes in the character's vertex order: when a
// paired frame's vertex count differs from the truth's (a mesh file of another topology), it is
// absent.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/jitter_metrics.h"
#include "eval/pose_metrics.h"
#include "eval/surface_metrics.h"
#include "eval/vertex_error.h"

namespace deepcap {

struct EvaluationOptions {
  std::string dataset;       // sequence folder with gt/
  std::string prediction;    // prediction folder
  std::string input_camera;  // empty: the sequence's first camera
  JointSet joints = JointSet::k14;
  int pose_every = 10;      // every n-th of the sequence's frames (in its frame order)
  int surface_every = 100;  // 0: no surface metrics
};

struct EvaluationReport {
  std::string input_camera;
  JointSet joints = JointSet::k14;
  std::vector<PoseFrameMetrics> pose;
  PoseSummary pose_summary;
  std::vector<SurfaceFrameMetrics> surface;
  std::optional<SurfaceSummary> surface_summary;  // absent without predicted meshes
  // Over every frame with predicted and true meshes (eval/jitter_metrics.h); absent without.
  std::optional<AccelerationSummary> acceleration;
  // Over every frame with predicted and true meshes (eval/vertex_error.h); absent without.
  std::optional<VertexErrorSummary> vertex_error;
};

// Throws Error naming the file, frame and landmark when the prediction misses what the protocol
// needs or holds non-finite values.
EvaluationReport RunEvaluation(const EvaluationOptions& options);

// One line for stderr: how many of the sequence's `num_frames` frames the report scored for pose
// and surface and with which steps, and for the vertex error when it has one; when a step leaves
// fewer than 10 pose or 5 surface frames, it says which flags score every frame.
std::string DescribeFrameCoverage(const EvaluationReport& report, const EvaluationOptions& options,
                                  int num_frames);

// {"GLE_mm","PCK3D","AUC","MPJPE_PA_mm","AMVIoU","RVIoU","SVIoU","frames_pose","frames_surface",
//  "joint_set","input_camera","accel_error_mm","accel_mm","accel_gt_mm","frames_accel",
//  "vertex_mean_mm","vertex_median_mm","vertex_p95_mm","vertex_max_mm","hand_vertex_mean_mm",
//  "hand_vertex_p95_mm","frames_vertex"}; absent or undefined values are null (the hand figures
//  also when the skeleton has no hand joint), absent frame counts 0.
nlohmann::json ReportToJson(const EvaluationReport& report);
// A paper-style table, one row per report; V50(mm) and V95(mm) are the median and p95 vertex
// errors.
std::string FormatReportTable(const std::vector<EvaluationReport>& reports,
                              const std::vector<std::string>& labels);
// One row per evaluated frame: frame,GLE_mm,PCK3D,AUC,MPJPE_PA_mm,AMVIoU,RVIoU,SVIoU,IoU_<cam>...
// (empty fields where a frame was not evaluated for that metric). Written atomically.
void WritePerFrameCsv(const std::string& path, const EvaluationReport& report,
                      const std::vector<std::string>& camera_names);
// The 3DPCK-versus-threshold curve of each report as a PNG, written atomically.
void WritePckPlot(const std::string& path, const std::vector<EvaluationReport>& reports,
                  const std::vector<std::string>& labels);

}  // namespace deepcap
