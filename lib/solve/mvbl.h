// The multi-view baseline (MVBL): per-frame fitting of the character to multi-view detections
// and silhouettes, as the paper's upper bound and as the studio's main job.
//  - Pose stage: DOFs (theta, alpha) and t minimise L_kp + L_limit over all cameras, from the
//    previous frame's solution (first frame: the global alignment plus root-rotation restarts).
//    Bad detections (misses, left/right swaps) are handled by iteratively reweighting each
//    detection's confidence with a Huber weight on its reprojection error.
//  - Deformation stage: A and T minimise L_sil + L_kpg + L_arap with the pose fixed, from the
//    previous frame's deformation.
//  - Optional joint refinement: DOFs, t, A and T together over all five terms.
// DOFs that drive prismatic joints (the root translation, which t replaces, and the
// person-specific bone scales) stay at the character's rest values; DOFs that move no landmark
// (fingers, face) keep their starting values in the pose stage, since no detection constrains
// them; the optional joint refinement frees them.
#pragma once

#include <Eigen/Core>
#include <vector>

#include <memory>
#include <string>

#include <ceres/problem.h>

#include "layers/deformation_layer.h"
#include "losses/frame_energy.h"
#include "losses/pose_prior_term.h"
#include "model/camera.h"
#include "model/character.h"
#include "model/embedded_graph.h"
#include "solve/dense_pose_solver.h"
#include "solve/node_block_solver.h"

namespace deepcap {

// The deformation stage's solver: our node-block Levenberg-Marquardt (solve/node_block_solver.h:
// the same iteration as Ceres', on the non-zero rows only) with conjugate gradients or CHOLMOD
// for its steps, or Ceres' SPARSE_NORMAL_CHOLESKY, for comparison.
enum class MvblDeformationSolver { kConjugateGradients, kCholesky, kCeres };
// The pose stage's: our dense Levenberg-Marquardt over the free DOFs and t
// (solve/dense_pose_solver.h), or Ceres' DENSE_QR with the held DOFs in a SubsetManifold.
enum class MvblPoseSolver { kDense, kCeres };

struct MvblOptions {
  bool pose_stage = true;
  bool deformation_stage = true;
  // ARAP at a tenth of the library default: on the DDC recipe's test frames it lifts AMVIoU
  // from 92.7% to 95.1% and lowers the median vertex error from 10.2 to 6.9 mm. Four rows per
  // silhouette block: a DDC vertex is a boundary vertex in at most 4 of 14 cameras 90% of the
  // time, and cost and gradient are exact either way (SilhouetteCost's compact layout).
  LossWeights weights = [] {
    LossWeights w;
    w.arap = 0.1;
    return w;
  }();
  LossLayout layout = [] {
    LossLayout l;
    l.silhouette_rows = 4;
    return l;
  }();
  double huber_px = 8.0;  // reprojection error beyond which a detection is down-weighted
  // Pose solves with updated detection weights, at most: the rounds stop once no weight changes
  // (with clean detections after the first).
  int reweighting_rounds = 3;
  int pose_iterations = 50;
  // Few: with the previous frame's deformation (and trust region) as the start, the cost settles
  // within 3 to 4 Levenberg-Marquardt steps. On 40 DDC test frames 4 instead of 6 cost 0.02
  // AMVIoU points and a third of the time.
  int deformation_iterations = 4;
  // Optional joint refinement after both stages: DOFs, t, A and T together over all five terms
  // (the silhouette and keypoint-graph terms with their pose derivatives), from the stages'
  // solution, with the pose stage's detection weights and its DOF prior. All but the prismatic
  // DOFs are free, the ones no landmark moves included (the silhouettes see the hands' pose).
  // 0 iterations: off.
  int refinement_iterations = 0;
  // L_kp's weight in the refinement: its ~300 keypoint rows face ~11 000 silhouette rows there.
  // With 1, 4 iterations on 10 DDC test frames dragged the joints off (GLE 3.3 -> 5.7 mm); with
  // 10 they improve the fit (GLE 3.3 -> 3.0 mm, AMVIoU 94.9 -> 96.2 %, median vertex error to
  // the truth 9.2 -> 5.2 mm).
  double refinement_keypoint_weight = 10.0;
  // Hand stage, between the pose and deformation stages, with a graph and the masks: the DOFs
  // that move no landmark (wrists, fingers, ...: the pose stage holds them) fitted to the
  // silhouettes of the vertices they move, by L_sil with its pose derivatives, the rest of the
  // pose, t and the deformation (the previous frame's) held, with a prior towards their start
  // (px^2 per DOF unit^2). The wrists and forearm rolls are among those DOFs: a wrist landmark
  // sees neither (model/landmark_dofs.h). 5 iterations cut the vertex error's p95 on 40-frame
  // DDC test clips from 54.9 to 33.8 mm (800:840) and from 48.2 to 11.9 mm (940:980), and lift
  // AMVIoU by 1.6 and 2.1 points; on six clips of 800:1000 the p95 is 11-34 mm (29-46 mm with
  // the wrists left to the pose stage). A prior of 300 or 3000 gave 36.2 and 36.7 mm on
  // 800:840. 0 iterations: off.
  int hand_iterations = 5;
  double hand_prior_weight = 1000.0;
  // L_limit on those DOFs (px^2 per unit^2 beyond a limit). Off: at 1000 it kept the fingers in
  // their range, but the p95 moved both ways on those clips (800:840: 33.8 -> 35.3 mm).
  double hand_limit_weight = 0.0;
  int root_restarts = 4;  // first frame: root rotations about the vertical axis tried
  // Weak pull of the DOFs towards the start of the frame (the previous solution), px^2 per
  // DOF unit^2 (PosePriorTerm): it settles what the landmarks do not observe (redundant spine
  // joints, limb twist).
  double dof_prior_weight = 100.0;
  MvblDeformationSolver deformation_solver = MvblDeformationSolver::kConjugateGradients;
  MvblPoseSolver pose_solver = MvblPoseSolver::kDense;
  bool log_solver = false;  // Ceres' progress and full reports of the sparse stages to stderr
};

// A frame's status: fitted, or, when it could not be fitted (no usable detection, a solution that
// is not finite, a solver failure), the solution it started from kept: the previous frame's
// ("held"; with a start from a prediction, that start) or, with no fitted frame before it, the
// initial pose ("initial": the rest pose at
// t = 0, undeformed). A frame after an initial one starts as a first frame does.
constexpr const char* kMvblFitted = "fitted";
constexpr const char* kMvblHeld = "held";
constexpr const char* kMvblInitial = "initial";

struct MvblFrameResult {
  std::string status = kMvblFitted;
  // What was degenerate in the frame, each once, in the order found: the observations' warnings
  // (solve/frame_observations_io.h) and the solver's: "no_detections", "one_camera" (a rig of
  // one), "detections_in_one_camera:<cam>", "behind_camera:<cam>/landmark <m>" (a detection whose
  // fitted landmark lies behind its camera: it cannot be compared with a projection and is left
  // out), "non_finite_solution", "solver_failed: <why>".
  std::vector<std::string> warnings;
  Eigen::VectorXd dofs;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // t, mm
  std::vector<double> node_euler, node_translation;       // A, T (empty without a graph)
  // The deformation solver's trust-region radius at the end of the frame, where the next frame's
  // solve starts (0: its default start); kept by mvbl's progress so a resumed run continues alike.
  double deformation_radius = 0;
  std::map<std::string, double> cost_before, cost_after;  // by term name
  int pose_iterations = 0, hand_iterations = 0, deformation_iterations = 0,
      refinement_iterations = 0;
  double pose_seconds = 0, hand_seconds = 0, deformation_seconds = 0, refinement_seconds = 0;
  // The joint energy (all terms and the DOF prior) before and after the refinement.
  double refinement_cost_before = 0, refinement_cost_after = 0;
};

class MvblSolver {
 public:
  // References must outlive the solver. `graph` may be null (pose stage only).
  MvblSolver(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
             const MvblOptions& options);

  // Fits one frame; `previous` (may be null) is the last frame's solution. The deformation
  // stage's problem is built at the first frame and reused (its structure does not change
  // between frames), so one solver fits one sequence at a time. Degenerate frames go on (see
  // MvblFrameResult's status and warnings): the result is always finite.
  // `start` (may be null; solve/mvbl_init.h): the frame starts from its dofs, translation and
  // (when not empty) node A, T instead of the previous solution's, and as a next frame does:
  // no global alignment and no root restarts. The deformation solver's trust region still
  // comes from `previous`.
  MvblFrameResult SolveFrame(const FrameObservations& observations, const MvblFrameResult* previous,
                             const MvblFrameResult* start = nullptr);

  // World landmarks (mm) of a solution: FK(dofs) + t.
  std::vector<Eigen::Vector3d> Landmarks(const MvblFrameResult& result) const;
  // World surface (mm) of a solution: the deformation layer with its A, T when the solver has a
  // graph and the result a deformation, else the template skinned by dual quaternions; then + t.
  std::vector<Eigen::Vector3d> Surface(const MvblFrameResult& result) const;

 private:
  void SolveStages(const FrameObservations& observations, bool first_frame,
                   MvblFrameResult* result);
  void SolvePose(const FrameObservations& observations, bool first_frame, MvblFrameResult* result);
  void SolveHands(const FrameObservations& observations, MvblFrameResult* result);
  void SolveDeformation(const FrameObservations& observations, MvblFrameResult* result);
  void SolveRefinement(const FrameObservations& observations, MvblFrameResult* result);

  const Character& character_;
  const EmbeddedGraph* graph_;
  const Rig& rig_;
  MvblOptions options_;
  std::unique_ptr<DeformationLayer> layer_;  // with a graph
  // The deformation stage's energy, built at the first frame and re-targeted to each frame.
  std::unique_ptr<FrameEnergy> deformation_energy_;
  std::unique_ptr<NodeBlockSolver> deformation_solver_;
  // The pose stage's energy (L_kp, L_limit and the DOF prior), reused for every round, restart
  // and frame.
  std::unique_ptr<FrameEnergy> pose_energy_;
  PosePriorTerm* pose_prior_ = nullptr;           // owned by pose_energy_
  std::unique_ptr<DensePoseSolver> pose_solver_;  // with MvblPoseSolver::kDense
  // The hand stage's energy (L_sil of hand_vertices_ with pose derivatives, a DOF prior) and
  // solver over hand_dofs_.
  std::unique_ptr<FrameEnergy> hand_energy_;
  PosePriorTerm* hand_prior_ = nullptr;  // owned by hand_energy_
  std::unique_ptr<DensePoseSolver> hand_solver_;
  std::vector<int> hand_dofs_;      // move no landmark, not prismatic
  std::vector<int> hand_vertices_;  // skinned to a joint they move
  // The refinement's energy, likewise reused, and the pose stage's reweighted detections.
  FrameObservations refinement_observations_;
  std::unique_ptr<FrameEnergy> refinement_energy_;
  PosePriorTerm* refinement_prior_ = nullptr;  // owned by refinement_energy_
  std::vector<std::vector<Eigen::Vector3d>> pose_keypoints_;
  std::vector<int> fixed_dofs_;      // drive prismatic joints or move no landmark
  std::vector<int> prismatic_dofs_;  // drive prismatic joints
  int root_rotation_dof_ = -1;       // rotates the root about the vertical axis, for restarts
};

}  // namespace deepcap
