#include "eval/pose_metrics.h"

#include <cmath>

#include "core/error.h"
#include "eval/procrustes.h"

namespace deepcap {

const std::array<std::string, kNumEvalJoints>& EvalJointNames() {
  static const std::array<std::string, kNumEvalJoints> names = {
      "head_top", "neck",    "r_shoulder", "r_elbow", "r_wrist", "l_shoulder",
      "l_elbow",  "l_wrist", "r_hip",      "r_knee",  "r_ankle", "l_hip",
      "l_knee",   "l_ankle", "pelvis",     "spine",   "head"};
  return names;
}

const std::array<int, kNumEvalJoints>& EvalJointParents() {
  // head_top<-head, neck<-spine, shoulders<-neck, elbows<-shoulders, wrists<-elbows,
  // hips<-pelvis, knees<-hips, ankles<-knees, spine<-pelvis, head<-neck.
  static const std::array<int, kNumEvalJoints> parents = {16, 15, 1,  2,  3,  1,  5,  6, 14,
                                                          8,  9,  14, 11, 12, -1, 14, 1};
  return parents;
}

JointSet JointSetFromCount(int count) {
  if (count == 14) return JointSet::k14;
  if (count == 17) return JointSet::k17;
  throw Error("joint set: expected 14 or 17, found '" + std::to_string(count) + "'");
}

int NumJoints(JointSet set) { return static_cast<int>(set); }

EvalJoints GatherEvalJoints(const NamedPoints& points, int frame, const std::string& source) {
  EvalJoints joints;
  const auto& names = EvalJointNames();
  for (int j = 0; j < kNumEvalJoints; ++j) {
    bool found = false;
    for (const auto& [name, position] : points) {
      if (name != names[j]) continue;
      if (!position.allFinite()) {
        throw Error(source + ": frame " + std::to_string(frame) + ": landmark '" + names[j] +
                    "' is not finite");
      }
      joints[j] = position;
      found = true;
      break;
    }
    if (!found) {
      throw Error(source + ": frame " + std::to_string(frame) + ": expected landmark '" + names[j] +
                  "'");
    }
  }
  return joints;
}

const std::vector<double>& PckThresholds() {
  static const std::vector<double> thresholds = [] {
    std::vector<double> t;
    for (int i = 0; i <= 30; ++i) t.push_back(5.0 * i);
    return t;
  }();
  return thresholds;
}

double PckPercent(const std::vector<double>& errors_mm, double threshold_mm) {
  if (errors_mm.empty()) return 0.0;
  int below = 0;
  for (double e : errors_mm) below += e < threshold_mm;
  return 100.0 * below / static_cast<double>(errors_mm.size());
}

double AucPercent(const std::vector<double>& errors_mm) {
  double sum = 0.0;
  for (double t : PckThresholds()) sum += PckPercent(errors_mm, t);
  return sum / static_cast<double>(PckThresholds().size());
}

EvalJoints RescaleToGroundTruth(const EvalJoints& predicted, const EvalJoints& ground_truth) {
  const auto& parents = EvalJointParents();
  EvalJoints rescaled;
  std::array<bool, kNumEvalJoints> done{};
  rescaled[kPelvisJoint] = ground_truth[kPelvisJoint];
  done[kPelvisJoint] = true;
  // Parents are placed before children by repeated passes (the tree is 4 levels deep).
  for (int pass = 0; pass < kNumEvalJoints; ++pass) {
    bool all = true;
    for (int j = 0; j < kNumEvalJoints; ++j) {
      if (done[j]) continue;
      const int p = parents[j];
      if (!done[p]) {
        all = false;
        continue;
      }
      const Eigen::Vector3d bone = predicted[j] - predicted[p];
      const double norm = bone.norm();
      const double length = (ground_truth[j] - ground_truth[p]).norm();
      rescaled[j] = rescaled[p];
      if (norm > 0.0) rescaled[j] += (length / norm) * bone;
      done[j] = true;
    }
    if (all) break;
  }
  return rescaled;
}

PoseFrameMetrics EvaluatePoseFrame(int frame, const EvalJoints& predicted,
                                   const EvalJoints& ground_truth, JointSet set) {
  PoseFrameMetrics m;
  m.frame = frame;
  m.gle_mm = (predicted[kPelvisJoint] - ground_truth[kPelvisJoint]).norm();
  const EvalJoints rescaled = RescaleToGroundTruth(predicted, ground_truth);
  const int n = NumJoints(set);
  std::vector<Eigen::Vector3d> raw(n), gt(n);
  for (int j = 0; j < n; ++j) {
    m.errors_mm.push_back((rescaled[j] - ground_truth[j]).norm());
    raw[j] = predicted[j];
    gt[j] = ground_truth[j];
  }
  m.pck = PckPercent(m.errors_mm, kPckThresholdMm);
  for (double t : PckThresholds()) m.pck_curve.push_back(PckPercent(m.errors_mm, t));
  m.auc = AucPercent(m.errors_mm);
  const Similarity align = AlignSimilarity(raw, gt);
  double sum = 0.0;
  for (int j = 0; j < n; ++j) sum += (align.Apply(raw[j]) - gt[j]).norm();
  m.mpjpe_pa_mm = sum / n;
  return m;
}

PoseSummary SummarizePose(const std::vector<PoseFrameMetrics>& frames) {
  if (frames.empty()) throw Error("pose metrics: expected at least one frame");
  PoseSummary s;
  s.frames = static_cast<int>(frames.size());
  s.pck_curve.assign(PckThresholds().size(), 0.0);
  for (const PoseFrameMetrics& f : frames) {
    s.gle_mm += f.gle_mm;
    s.pck += f.pck;
    s.auc += f.auc;
    s.mpjpe_pa_mm += f.mpjpe_pa_mm;
    for (size_t i = 0; i < s.pck_curve.size(); ++i) s.pck_curve[i] += f.pck_curve[i];
  }
  const double n = s.frames;
  s.gle_mm /= n;
  s.pck /= n;
  s.auc /= n;
  s.mpjpe_pa_mm /= n;
  for (double& v : s.pck_curve) v /= n;
  return s;
}

}  // namespace deepcap
