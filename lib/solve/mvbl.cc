#include "solve/mvbl.h"

#include <ceres/manifold.h>
#include <ceres/solver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/stopwatch.h"
#include "layers/global_alignment.h"
#include "layers/posed_surface.h"
#include "losses/limit_term.h"
#include "losses/silhouette_term.h"
#include "model/kinematics.h"
#include "model/landmark_dofs.h"

namespace deepcap {
namespace {

// Sparse normal Cholesky (SuiteSparse), single-threaded: the MVBL's solver for the stages with
// the graph's nodes.
ceres::Solver::Summary SolveSparse(int iterations, bool log, ceres::Problem* problem) {
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver.max_num_iterations = iterations;
  solver.minimizer_progress_to_stdout = log;
  // Quiet unless asked: a step that fails to evaluate (a landmark moved behind a camera) is
  // rejected as the trust region should, and the report names such detections.
  if (!log) solver.logging_type = ceres::SILENT;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem, &summary);
  if (log) std::fprintf(stderr, "%s\n", summary.FullReport().c_str());
  return summary;
}

// Appends `warning` unless it is there already.
void AddWarning(const std::string& warning, std::vector<std::string>* warnings) {
  if (std::find(warnings->begin(), warnings->end(), warning) == warnings->end())
    warnings->push_back(warning);
}

// Writes a solution's DOFs, t, A and T into an energy's parameters.
void LoadParameters(const MvblFrameResult& result, FrameParameters* parameters) {
  parameters->SetDofs(result.dofs);
  parameters->translation() = result.translation;
  if (parameters->NumNodes() > 0)
    parameters->SetDeformation(result.node_euler, result.node_translation);
}

// Reads an energy's parameters back into a solution.
void StoreParameters(const FrameParameters& parameters, MvblFrameResult* result) {
  result->dofs = parameters.dofs();
  result->translation = parameters.translation();
  if (parameters.NumNodes() > 0) {
    result->node_euler = parameters.NodeEulerVector();
    result->node_translation = parameters.NodeTranslationVector();
  }
}

}  // namespace

MvblSolver::MvblSolver(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
                       const MvblOptions& options)
    : character_(character), graph_(graph), rig_(rig), options_(options) {
  const Skeleton& skeleton = character.skeleton;
  if (graph) layer_ = std::make_unique<DeformationLayer>(character, *graph);
  for (int d = 0; d < skeleton.NumDofs(); ++d) {
    bool prismatic = false;
    for (const DofJoint& dj : skeleton.dofs[d].joints)
      prismatic |= skeleton.joints[dj.joint].type == JointType::kPrismatic && dj.weight != 0.0;
    if (prismatic) fixed_dofs_.push_back(d);
  }
  prismatic_dofs_ = fixed_dofs_;
  // DOFs that move no landmark (wrists, forearm roll, fingers, face bones, ...) are unobserved
  // by the keypoint term: keep them at their starting values rather than let them drift.
  const std::vector<bool> moves_landmark = DofsMovingLandmarks(skeleton, character.landmarks);
  for (int d = 0; d < skeleton.NumDofs(); ++d) {
    if (!moves_landmark[d] &&
        std::find(fixed_dofs_.begin(), fixed_dofs_.end(), d) == fixed_dofs_.end())
      fixed_dofs_.push_back(d);
  }
  std::sort(fixed_dofs_.begin(), fixed_dofs_.end());
  // The hand stage's DOFs (held, not prismatic), the joints they move (with their descendants)
  // and the vertices skinned to those.
  std::vector<bool> moved(skeleton.NumJoints(), false);
  for (int d : fixed_dofs_) {
    if (std::binary_search(prismatic_dofs_.begin(), prismatic_dofs_.end(), d)) continue;
    hand_dofs_.push_back(d);
    for (const DofJoint& dj : skeleton.dofs[d].joints)
      moved[dj.joint] = moved[dj.joint] || dj.weight;
  }
  for (int j = 0; j < skeleton.NumJoints(); ++j)  // parents come before their children
    if (skeleton.joints[j].parent >= 0 && moved[skeleton.joints[j].parent]) moved[j] = true;
  const Skin& skin = character.skin;
  for (int v = 0; v < skin.NumVertices(); ++v) {
    bool on_hand = false;
    for (int i = skin.vertex_begin[v]; i < skin.vertex_begin[v + 1]; ++i)
      on_hand |= skin.influence_weight[i] > 0 && moved[skin.bone_joint[skin.influence_bone[i]]];
    if (on_hand) hand_vertices_.push_back(v);
  }
  // The first revolute joint about the vertical: the body's heading, tried in restarts.
  for (int j = 0; j < skeleton.NumJoints() && root_rotation_dof_ < 0; ++j) {
    const Joint& joint = skeleton.joints[j];
    if (joint.type != JointType::kRevolute || skeleton.drivers()[j].empty()) continue;
    if (std::abs(std::abs((joint.orientation * joint.axis).y()) - 1.0) < 1e-6)
      root_rotation_dof_ = skeleton.drivers()[j][0].dof;
  }
}

std::vector<Eigen::Vector3d> MvblSolver::Landmarks(const MvblFrameResult& result) const {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(character_.skeleton, result.dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d> landmarks;
  LandmarkPositions(character_.skeleton, character_.landmarks, world_from_joint, &landmarks);
  for (Eigen::Vector3d& p : landmarks) p += result.translation;
  return landmarks;
}

std::vector<Eigen::Vector3d> MvblSolver::Surface(const MvblFrameResult& result) const {
  // A result without a deformation is the template skinned by dual quaternions.
  const bool deformed = layer_ && !result.node_euler.empty();
  return PosedSurface(character_, deformed ? layer_.get() : nullptr, result.dofs,
                      result.translation, deformed ? result.node_euler : std::vector<double>(),
                      deformed ? result.node_translation : std::vector<double>());
}

MvblFrameResult MvblSolver::SolveFrame(const FrameObservations& observations,
                                       const MvblFrameResult* previous,
                                       const MvblFrameResult* start_from) {
  const MvblFrameResult* from = start_from ? start_from : previous;
  MvblFrameResult result;
  result.dofs = from ? from->dofs : character_.rest_dofs;
  result.translation = from ? from->translation : Eigen::Vector3d::Zero();
  result.deformation_radius = previous ? previous->deformation_radius : 0.0;
  if (graph_) {
    const size_t size = 3 * graph_->NumNodes();
    const bool deformed =
        from && from->node_euler.size() == size && from->node_translation.size() == size;
    result.node_euler = deformed ? from->node_euler : std::vector<double>(size, 0.0);
    result.node_translation = deformed ? from->node_translation : std::vector<double>(size, 0.0);
  }
  if (options_.deformation_stage && graph_ &&
      observations.distance_fields.size() != static_cast<size_t>(rig_.Size()))
    throw Error("mvbl: the deformation stage needs one mask per camera");
  // A start that was never fitted (an initial pose) is no start: the frame begins as a first.
  const bool first_frame =
      start_from == nullptr && (previous == nullptr || previous->status == kMvblInitial);
  const MvblFrameResult start = result;
  const auto warn = [&result](const std::string& warning) {
    AddWarning(warning, &result.warnings);
  };
  const auto keep_start = [&](const std::string& why) {
    std::vector<std::string> warnings = std::move(result.warnings);
    result = start;
    result.warnings = std::move(warnings);
    result.status = first_frame ? kMvblInitial : kMvblHeld;
    if (!why.empty()) warn(why);
  };
  for (const std::string& warning : observations.warnings) warn(warning);

  // Detections the losses can use: finite, confident enough. NaN and infinities (which the
  // OpenPose reader already drops) and negative confidences count as missing.
  FrameObservations usable = observations;
  int cameras_with_detections = 0, last_camera = -1;
  for (int c = 0; c < rig_.Size(); ++c) {
    bool any = false;
    for (size_t m = 0; m < usable.keypoints[c].size(); ++m) {
      Eigen::Vector3d& d = usable.keypoints[c][m];
      if (!d.allFinite() || d[2] < 0) {
        warn("invalid_keypoint:" + rig_.cameras[c].name + "/landmark " + std::to_string(m));
        d.setZero();
      }
      any |= EffectiveConfidence(d[2]) > 0;
    }
    if (any) ++cameras_with_detections, last_camera = c;
  }
  if (rig_.Size() == 1) warn("one_camera");
  if (cameras_with_detections == 0) {
    // Nothing places the person: the pose (and the deformation, which needs it) stays.
    keep_start("no_detections");
    return result;
  }
  if (cameras_with_detections == 1 && rig_.Size() > 1)
    warn("detections_in_one_camera:" + rig_.cameras[last_camera].name);

  try {
    SolveStages(usable, first_frame, &result);
  } catch (const Error& e) {  // one frame's failure must not end a sequence's fit
    keep_start(std::string("solver_failed: ") + e.what());
    return result;
  }
  bool finite = result.dofs.allFinite() && result.translation.allFinite();
  for (const std::vector<double>* values : {&result.node_euler, &result.node_translation})
    for (double v : *values) finite &= std::isfinite(v);
  if (!finite) keep_start("non_finite_solution");
  return result;
}

void MvblSolver::SolveStages(const FrameObservations& observations, bool first_frame,
                             MvblFrameResult* result) {
  if (options_.pose_stage) SolvePose(observations, first_frame, result);
  // Detections whose landmark lies behind their camera at the pose: no projection to compare
  // with (the keypoint functor refuses to evaluate there, and the keypoint-graph one would pull
  // through the mirrored projection), so the later stages leave them out.
  FrameObservations in_front = observations;
  const std::vector<Eigen::Vector3d> landmarks = Landmarks(*result);
  for (int c = 0; c < rig_.Size(); ++c) {
    for (size_t m = 0; m < landmarks.size(); ++m) {
      Eigen::Vector3d& d = in_front.keypoints[c][m];
      if (EffectiveConfidence(d[2]) == 0.0 || rig_.cameras[c].Depth(landmarks[m]) > 0) continue;
      d.setZero();
      AddWarning("behind_camera:" + rig_.cameras[c].name + "/landmark " + std::to_string(m),
                 &result->warnings);
    }
  }
  // The hand stage needs the masks (the sequence's silhouettes are read for the deformation).
  if (options_.hand_iterations > 0 && graph_ && !hand_vertices_.empty() &&
      in_front.distance_fields.size() == static_cast<size_t>(rig_.Size()))
    SolveHands(in_front, result);
  if (options_.deformation_stage && graph_) SolveDeformation(in_front, result);
  if (options_.refinement_iterations > 0 && options_.pose_stage && options_.deformation_stage &&
      graph_)
    SolveRefinement(in_front, result);
}

void MvblSolver::SolvePose(const FrameObservations& observations, bool first_frame,
                           MvblFrameResult* result) {
  const auto start = std::chrono::steady_clock::now();
  const int num_landmarks = character_.landmarks.Size();
  std::vector<Eigen::VectorXd> starts = {result->dofs};
  if (first_frame && root_rotation_dof_ >= 0) {
    // Headings spread over the circle; the DOF's weight scales the joint angle.
    const double weight = character_.skeleton.dofs[root_rotation_dof_].joints[0].weight;
    for (int r = 1; r < options_.root_restarts; ++r) {
      Eigen::VectorXd dofs = result->dofs;
      dofs[root_rotation_dof_] += 2 * M_PI * r / options_.root_restarts / weight;
      starts.push_back(dofs);
    }
  }
  if (!pose_energy_) {
    LossLayout layout = options_.layout;
    layout.keypoint_translation = KeypointTranslation::kTranslationBlock;
    std::vector<std::unique_ptr<EnergyTerm>> terms =
        MakeTerms(kPoseTerms, options_.weights, layout);
    if (options_.dof_prior_weight > 0) {
      auto prior = std::make_unique<PosePriorTerm>(options_.dof_prior_weight);
      pose_prior_ = prior.get();
      terms.push_back(std::move(prior));
    }
    pose_energy_ = std::make_unique<FrameEnergy>(character_, nullptr, rig_, observations,
                                                 std::move(terms), StateOptions(layout));
    if (options_.pose_solver == MvblPoseSolver::kDense) {
      LevenbergMarquardtOptions solver;
      solver.max_iterations = options_.pose_iterations;
      pose_solver_ = std::make_unique<DensePoseSolver>(pose_energy_.get(), fixed_dofs_, solver);
    } else if (!fixed_dofs_.empty()) {
      pose_energy_->problem().SetManifold(
          pose_energy_->dofs_block(),
          new ceres::SubsetManifold(character_.skeleton.NumDofs(), fixed_dofs_));
    }
  }
  FrameEnergy& energy = *pose_energy_;
  FrameObservations weighted = observations;
  double best_cost = std::numeric_limits<double>::max();
  MvblFrameResult best = *result;
  for (const Eigen::VectorXd& initial : starts) {
    MvblFrameResult trial = *result;
    trial.dofs = initial;
    weighted.keypoints = observations.keypoints;
    for (int round = 0; round < options_.reweighting_rounds; ++round) {
      if (first_frame && round == 0) {
        // Start t at the closed-form global alignment of the rest landmarks.
        const GlobalAlignment alignment = GlobalAlignment::FromDetections(
            rig_, weighted.keypoints, num_landmarks, kMinKeypointConfidence);
        MvblFrameResult probe = trial;
        probe.translation.setZero();
        trial.translation = alignment.Translation(Landmarks(probe));
      }
      // A detection whose landmark lies behind its camera at the start cannot be evaluated (the
      // keypoint functor refuses): left out of this round. Steps that would move a weighted
      // landmark behind its camera fail to evaluate, and the solver rejects them.
      const std::vector<Eigen::Vector3d> at_start = Landmarks(trial);
      for (int c = 0; c < rig_.Size(); ++c)
        for (int m = 0; m < num_landmarks; ++m)
          if (rig_.cameras[c].Depth(at_start[m]) <= 0) {
            if (EffectiveConfidence(weighted.keypoints[c][m][2]) > 0)
              AddWarning("behind_camera:" + rig_.cameras[c].name + "/landmark " + std::to_string(m),
                         &trial.warnings);
            weighted.keypoints[c][m][2] = 0.0;
          }
      energy.SetObservations(weighted);
      if (pose_prior_) pose_prior_->SetTarget(initial);
      energy.parameters().SetDofs(trial.dofs);
      energy.parameters().translation() = trial.translation;
      if (round == 0 && &initial == &starts.front()) result->cost_before = energy.CostPerTerm();
      if (pose_solver_) {
        trial.pose_iterations += pose_solver_->Solve().iterations + 1;  // as Ceres counts
      } else {
        ceres::Solver::Options solver;
        solver.linear_solver_type = ceres::DENSE_QR;
        solver.max_num_iterations = options_.pose_iterations;
        solver.logging_type = ceres::SILENT;  // see SolveSparse
        solver.num_threads = 1;
        ceres::Solver::Summary summary;
        ceres::Solve(solver, &energy.problem(), &summary);
        trial.pose_iterations += static_cast<int>(summary.iterations.size());
      }
      trial.dofs = energy.parameters().dofs();
      trial.translation = energy.parameters().translation();
      // Huber weights from the reprojection errors of the original detections.
      const std::vector<Eigen::Vector3d> landmarks = Landmarks(trial);
      double cost = 0;
      bool reweighted = false;  // any weight other than this round's
      for (int c = 0; c < rig_.Size(); ++c) {
        const Camera& camera = rig_.cameras[c];
        for (int m = 0; m < num_landmarks; ++m) {
          const Eigen::Vector3d& d = observations.keypoints[c][m];
          const double sigma = EffectiveConfidence(d[2]);
          if (sigma == 0.0) continue;
          // Behind the camera: left out of the next round, and counted in the comparison of the
          // restarts as a detection at the Huber threshold.
          const bool behind = camera.Depth(landmarks[m]) <= 0;
          const double error =
              behind ? options_.huber_px : (camera.Project(landmarks[m]) - d.head<2>()).norm();
          const double w = error <= options_.huber_px ? 1.0 : options_.huber_px / error;
          cost += sigma * (error <= options_.huber_px
                               ? error * error
                               : options_.huber_px * (2 * error - options_.huber_px));
          const double weight = !behind && w * d[2] >= kMinKeypointConfidence ? w * d[2] : 0.0;
          reweighted |= weight != weighted.keypoints[c][m][2];
          weighted.keypoints[c][m][2] = weight;
        }
      }
      trial.cost_after = energy.CostPerTerm();
      // Unchanged weights make the next round this one's problem from its solution: done.
      const bool last = round + 1 == options_.reweighting_rounds || !reweighted;
      if (last && cost < best_cost) {
        best_cost = cost;
        best = trial;
        pose_keypoints_ = weighted.keypoints;
      }
      if (last) break;
    }
  }
  result->dofs = best.dofs;
  result->translation = best.translation;
  result->pose_iterations = best.pose_iterations;
  // The detections the chosen solve left out (behind their camera at a round's start), named.
  for (size_t w = result->warnings.size(); w < best.warnings.size(); ++w)
    AddWarning(best.warnings[w], &result->warnings);
  for (const auto& [term, cost] : best.cost_after) result->cost_after[term] = cost;
  result->pose_seconds = SecondsSince(start);
}

void MvblSolver::SolveHands(const FrameObservations& observations, MvblFrameResult* result) {
  const auto start = std::chrono::steady_clock::now();
  if (!hand_energy_) {
    SilhouetteTermOptions silhouette;
    silhouette.weight = options_.weights.silhouette;
    silhouette.rows = options_.layout.silhouette_rows;
    silhouette.couple_pose = true;
    silhouette.vertices = hand_vertices_;
    std::vector<std::unique_ptr<EnergyTerm>> terms;
    terms.push_back(std::make_unique<SilhouetteTerm>(silhouette));
    if (options_.hand_limit_weight > 0)
      terms.push_back(std::make_unique<LimitTerm>(options_.hand_limit_weight));
    auto prior = std::make_unique<PosePriorTerm>(options_.hand_prior_weight);
    hand_prior_ = prior.get();
    terms.push_back(std::move(prior));
    hand_energy_ = std::make_unique<FrameEnergy>(character_, graph_, rig_, observations,
                                                 std::move(terms), StateOptions(options_.layout));
    hand_energy_->state().SetDerivativeDofs(hand_dofs_);
    std::vector<int> held;
    for (int d = 0; d < character_.skeleton.NumDofs(); ++d)
      if (!std::binary_search(hand_dofs_.begin(), hand_dofs_.end(), d)) held.push_back(d);
    LevenbergMarquardtOptions solver;
    solver.max_iterations = options_.hand_iterations;
    hand_solver_ = std::make_unique<DensePoseSolver>(hand_energy_.get(), held, solver,
                                                     /*hold_translation=*/true);
  }
  FrameEnergy& energy = *hand_energy_;
  energy.SetObservations(observations);
  LoadParameters(*result, &energy.parameters());
  hand_prior_->SetTarget(result->dofs);
  result->hand_iterations = hand_solver_->Solve().iterations + 1;  // as Ceres counts
  result->dofs = energy.parameters().dofs();
  result->hand_seconds = SecondsSince(start);
}

void MvblSolver::SolveDeformation(const FrameObservations& observations, MvblFrameResult* result) {
  const auto start = std::chrono::steady_clock::now();
  if (!deformation_energy_) {
    deformation_energy_ =
        std::make_unique<FrameEnergy>(character_, graph_, rig_, observations, options_.weights,
                                      kDeformationTerms, options_.layout);
  }
  FrameEnergy& energy = *deformation_energy_;
  energy.SetObservations(observations);
  LoadParameters(*result, &energy.parameters());
  for (const auto& [term, cost] : energy.CostPerTerm()) result->cost_before[term] = cost;
  if (options_.deformation_solver == MvblDeformationSolver::kCeres) {
    const ceres::Solver::Summary summary =
        SolveSparse(options_.deformation_iterations, options_.log_solver, &energy.problem());
    result->deformation_iterations = static_cast<int>(summary.iterations.size());
  } else {
    if (!deformation_solver_) {
      NodeBlockSolverOptions solver;
      solver.max_iterations = options_.deformation_iterations;
      if (options_.deformation_solver == MvblDeformationSolver::kCholesky)
        solver.linear_solver = NodeBlockLinearSolver::kCholesky;
      deformation_solver_ = std::make_unique<NodeBlockSolver>(&energy, solver);
    }
    const NodeBlockSolverSummary summary = deformation_solver_->Solve(result->deformation_radius);
    result->deformation_radius = summary.final_radius;
    // Counted as Ceres counts: the start and every step tried.
    result->deformation_iterations = summary.iterations + 1;
    if (options_.log_solver)
      std::fprintf(stderr,
                   "deformation: cost %.6e -> %.6e, %d steps (%d accepted), evaluation %.1f ms, "
                   "linear solves %.1f ms, cg %d\n",
                   summary.initial_cost, summary.final_cost, summary.iterations,
                   summary.successful_steps, 1e3 * summary.evaluate_seconds,
                   1e3 * summary.linear_seconds, summary.inner_iterations);
  }
  result->node_euler = energy.parameters().NodeEulerVector();
  result->node_translation = energy.parameters().NodeTranslationVector();
  for (const auto& [term, cost] : energy.CostPerTerm()) result->cost_after[term] = cost;
  result->deformation_seconds = SecondsSince(start);
}

void MvblSolver::SolveRefinement(const FrameObservations& observations, MvblFrameResult* result) {
  const auto start = std::chrono::steady_clock::now();
  refinement_observations_ = observations;
  refinement_observations_.keypoints = pose_keypoints_;
  const int num_dofs = static_cast<int>(result->dofs.size());
  if (!refinement_energy_) {
    LossWeights weights = options_.weights;
    weights.keypoint = options_.refinement_keypoint_weight;
    LossLayout layout = options_.layout;
    layout.couple_pose = true;
    layout.keypoint_translation = KeypointTranslation::kTranslationBlock;
    std::vector<std::unique_ptr<EnergyTerm>> terms =
        MakeTerms(kPoseTerms | kDeformationTerms, weights, layout);
    if (options_.dof_prior_weight > 0) {
      auto prior = std::make_unique<PosePriorTerm>(options_.dof_prior_weight);
      refinement_prior_ = prior.get();
      terms.push_back(std::move(prior));
    }
    refinement_energy_ = std::make_unique<FrameEnergy>(
        character_, graph_, rig_, refinement_observations_, std::move(terms), StateOptions(layout));
    FrameEnergy& energy = *refinement_energy_;
    // The DOFs no landmark moves (wrists, fingers, face) are free here: the silhouettes see them,
    // and the prior towards the pose stage's values keeps them from drifting.
    const std::vector<int>& held = prismatic_dofs_;
    if (!held.empty()) {
      energy.problem().SetManifold(energy.dofs_block(), new ceres::SubsetManifold(num_dofs, held));
    }
    std::vector<int> free_dofs;
    for (int d = 0; d < num_dofs; ++d)
      if (!std::binary_search(held.begin(), held.end(), d)) free_dofs.push_back(d);
    energy.state().SetDerivativeDofs(free_dofs);
  }
  FrameEnergy& energy = *refinement_energy_;
  energy.SetObservations(refinement_observations_);
  LoadParameters(*result, &energy.parameters());
  // The pose stage's prior, now towards its solution.
  if (refinement_prior_) refinement_prior_->SetTarget(result->dofs);
  result->refinement_cost_before = energy.Evaluate(kAllGroups, nullptr);
  const ceres::Solver::Summary summary =
      SolveSparse(options_.refinement_iterations, options_.log_solver, &energy.problem());
  result->refinement_iterations = static_cast<int>(summary.iterations.size());
  StoreParameters(energy.parameters(), result);
  result->refinement_cost_after = energy.Evaluate(kAllGroups, nullptr);
  for (const auto& [term, cost] : energy.CostPerTerm()) result->cost_after[term] = cost;
  result->refinement_seconds = SecondsSince(start);
}

}  // namespace deepcap
