// The sparse keypoint loss L_kp (Eq. 6) as one Ceres cost function with an analytic Jacobian:
//   L_kp = sum_c,m lambda_m sigma_cm || pi_c(P_m) - p_cm ||^2
// with P_m = world_from_model * FK_m(dofs) + t. Residuals, camera-major: for camera c and
// landmark m, residuals 2(c M + m) + {0, 1} = sqrt(weight lambda_m sigma_cm) (pi_c(P_m) - p_cm),
// so the cost Ceres reports (half the squared norm) is weight / 2 * L_kp. sigma_cm is
// EffectiveConfidence (0 below 0.4; 0 for a non-finite detection); residuals with sigma = 0 are
// zero, and so are their Jacobian rows.
// Parameter blocks: [dofs (D)] and, with KeypointTranslation::kTranslationBlock, [t (3), mm].
// With kGlobalAlignment, t is the closed form of layers/global_alignment.h computed from the
// current landmarks, and its derivative flows into the DOF Jacobian (the root translation DOFs
// then have exactly zero derivative, since t cancels them).
// world_from_model is a fixed rigid transform applied before t: R_c'^T for PoseNet outputs
// (camera-relative root rotation), identity in MVBL.
// Evaluate does not allocate once its thread has evaluated a cost of the same size (thread_local
// scratch), so Ceres may call it from several threads.
#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "layers/global_alignment.h"
#include "layers/landmark_jacobian.h"
#include "losses/observations.h"
#include "model/camera.h"
#include "model/landmarks.h"
#include "model/skeleton.h"

namespace deepcap {

enum class KeypointTranslation { kTranslationBlock, kGlobalAlignment };

struct KeypointCostOptions {
  KeypointTranslation translation = KeypointTranslation::kTranslationBlock;
  double weight = 1.0;
  RigidTransformd world_from_model;  // identity by default
};

class KeypointCost final : public ceres::CostFunction {
 public:
  // Keeps a reference to `skeleton` (it must outlive the cost); copies the rest.
  // observations.keypoints[c][m] for every camera of `rig` and landmark of `landmarks`.
  KeypointCost(const Skeleton& skeleton, const LandmarkSet& landmarks, const Rig& rig,
               const FrameObservations& observations, const KeypointCostOptions& options = {});

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  int NumCameras() const { return rig_.Size(); }
  int NumLandmarks() const { return static_cast<int>(landmarks_.landmarks.size()); }
  const KeypointCostOptions& options() const { return options_; }
  const GlobalAlignment& alignment() const { return alignment_; }

  // lambda_m, one per landmark (all 1 at construction). Not thread-safe: change them between
  // solves or evaluations, never while Ceres evaluates the cost.
  void SetLandmarkWeights(const std::vector<double>& lambda);
  const std::vector<double>& landmark_weights() const { return lambda_; }
  // New detections (same cameras and landmarks), e.g. the next frame's or training sample's, for
  // a reused problem; with kGlobalAlignment the alignment is recomputed from them. Like the
  // landmark weights, change them between evaluations only. No allocation once warm.
  void SetDetections(const std::vector<std::vector<Eigen::Vector3d>>& keypoints);
  // A new world_from_model (e.g. R_c'^T of another sample's input camera).
  void SetWorldFromModel(const RigidTransformd& world_from_model);

  // P_m (world mm) for the parameters Evaluate takes; the translation used goes to *translation.
  void LandmarksInWorld(double const* const* parameters, std::vector<Eigen::Vector3d>* landmarks,
                        Eigen::Vector3d* translation = nullptr) const;

 private:
  void UpdateScales();
  void UpdatePattern();  // kept_entries_ and alignment_runs_ for the current alignment
  void CopyDetections(const std::vector<std::vector<Eigen::Vector3d>>& keypoints);

  const Skeleton& skeleton_;
  LandmarkSet landmarks_;
  Rig rig_;
  KeypointCostOptions options_;
  std::vector<Eigen::Vector2d> detections_;  // [c M + m]
  std::vector<double> sigma_;                // [c M + m], effective confidence
  std::vector<double> lambda_;               // [m]
  std::vector<double> scales_;               // sqrt(weight lambda_m sigma_cm), [c M + m]
  LandmarkJacobian landmark_jacobian_;
  GlobalAlignment alignment_;
  // The pattern entries of landmark_jacobian_ that can be non-zero, grouped by landmark:
  // kept_entries_[kept_begin_[m] .. kept_begin_[m + 1]). With kGlobalAlignment a DOF that moves all
  // landmarks alike is dropped: without regularisation sum_m G_m = -I, so t cancels it exactly
  // and its derivative is set to exactly zero instead of a rounding residue.
  std::vector<int> kept_entries_;
  std::vector<int> kept_begin_;
  // kGlobalAlignment: (first DOF, count) runs covering the DOFs that move a used landmark.
  std::vector<std::pair<int, int>> alignment_runs_;
  std::vector<char> moves_;  // scratch of UpdatePattern: DOF moves a used landmark
};

}  // namespace deepcap
