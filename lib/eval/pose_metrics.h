// 3D pose metrics of the community protocol (DESIGN.md §5): GLE, 3DPCK@150 mm, AUC and
// Procrustes-aligned MPJPE over the 14 (VNect/MPI-INF-3DHP) or 17 joints.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "io/points_json.h"

namespace deepcap {

// The 17 evaluation joints, by landmark name; the first 14 are the 14-joint set.
constexpr int kNumEvalJoints = 17;
const std::array<std::string, kNumEvalJoints>& EvalJointNames();
constexpr int kPelvisJoint = 14;  // the root
// Parent of each evaluation joint in the tree pelvis->spine->neck->head->head_top,
// neck->shoulders->elbows->wrists, pelvis->hips->knees->ankles; -1 for the pelvis.
const std::array<int, kNumEvalJoints>& EvalJointParents();

enum class JointSet { k14 = 14, k17 = 17 };
// 14 or 17; anything else throws Error.
JointSet JointSetFromCount(int count);
int NumJoints(JointSet set);

using EvalJoints = std::array<Eigen::Vector3d, kNumEvalJoints>;

// The 17 joints of `points` (frame `frame` of `source`). Throws Error naming the source, the frame
// and the landmark when one is missing or not finite.
EvalJoints GatherEvalJoints(const NamedPoints& points, int frame, const std::string& source);

// PCK thresholds 0, 5, ..., 150 mm (31 values).
const std::vector<double>& PckThresholds();
constexpr double kPckThresholdMm = 150.0;
// Percentage of errors strictly below the threshold (so 0 mm counts nothing, as in the
// MPI-INF-3DHP evaluation code).
double PckPercent(const std::vector<double>& errors_mm, double threshold_mm);
// 100 x mean over PckThresholds() of the fraction below each; a perfect prediction scores
// 100 x 30/31 = 96.774 because nothing is below 0 mm.
double AucPercent(const std::vector<double>& errors_mm);

// The prediction rebuilt with the ground truth's root and bone lengths and its own bone
// directions (a zero-length predicted bone stays zero-length).
EvalJoints RescaleToGroundTruth(const EvalJoints& predicted, const EvalJoints& ground_truth);

struct PoseFrameMetrics {
  int frame = 0;
  double gle_mm = 0;              // |predicted pelvis - gt pelvis|, world, no alignment
  double pck = 0;                 // %, root-aligned and bone-rescaled, < 150 mm
  double auc = 0;                 // %, same errors
  double mpjpe_pa_mm = 0;         // mean error after similarity Procrustes of the RAW prediction
  std::vector<double> errors_mm;  // per joint of the set: root-aligned, rescaled
  std::vector<double> pck_curve;  // % per PckThresholds()
};

// MPJPE uses the raw (not bone-rescaled) prediction: Procrustes already removes the global scale,
// and rescaling first would hide the bone-length errors the paper's MPJPE is meant to show.
PoseFrameMetrics EvaluatePoseFrame(int frame, const EvalJoints& predicted,
                                   const EvalJoints& ground_truth, JointSet set);

struct PoseSummary {
  int frames = 0;
  double gle_mm = 0, pck = 0, auc = 0, mpjpe_pa_mm = 0;  // means over frames
  std::vector<double> pck_curve;                         // mean % per threshold
};
// Throws Error for no frames.
PoseSummary SummarizePose(const std::vector<PoseFrameMetrics>& frames);

}  // namespace deepcap
