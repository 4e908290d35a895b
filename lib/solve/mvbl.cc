#include "solve/mvbl.h"

#include <ceres/manifold.h>
#include <ceres/normal_prior.h>
#include <ceres/solver.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"
#include "layers/global_alignment.h"
#include "model/kinematics.h"

namespace deepcap {
namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Sparse normal Cholesky (SuiteSparse), single-threaded: the MVBL's solver for the stages with
// the graph's nodes.
ceres::Solver::Summary SolveSparse(int iterations, ceres::Problem* problem) {
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver.max_num_iterations = iterations;
  solver.minimizer_progress_to_stdout = std::getenv("DEEPCAP_DEBUG_SOLVE") != nullptr;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem, &summary);
  if (std::getenv("DEEPCAP_DEBUG_SOLVE"))
    std::fprintf(stderr, "%s\n", summary.FullReport().c_str());
  return summary;
}

// Writes a solution's DOFs, t, A and T into a frame state's parameter storage.
void LoadParameters(const MvblFrameResult& result, FrameState* state) {
  std::copy(result.dofs.data(), result.dofs.data() + result.dofs.size(), state->dofs.data());
  state->translation = result.translation;
  std::copy(result.node_euler.begin(), result.node_euler.end(), state->node_euler.begin());
  std::copy(result.node_translation.begin(), result.node_translation.end(),
            state->node_translation.begin());
}

}  // namespace

MvblSolver::MvblSolver(const Character& character, const EmbeddedGraph* graph, const Rig& rig,
                       const MvblOptions& options)
    : character_(character), graph_(graph), rig_(rig), options_(options) {
  const Skeleton& skeleton = character.skeleton;
  if (graph) layer_ = std::make_unique<DeformationLayer>(character, *graph);
  ComputeWorldFromJoint(skeleton, character.rest_dofs.data(), &rest_joint_from_world_);
  for (RigidTransformd& t : rest_joint_from_world_) t = t.Inverse();
  for (int d = 0; d < skeleton.NumDofs(); ++d) {
    bool prismatic = false;
    for (const DofJoint& dj : skeleton.dofs[d].joints)
      prismatic |= skeleton.joints[dj.joint].type == JointType::kPrismatic && dj.weight != 0.0;
    if (prismatic) fixed_dofs_.push_back(d);
  }
  prismatic_dofs_ = fixed_dofs_;
  // DOFs that move no landmark (fingers, face bones, ...) are unobserved by the keypoint term:
  // keep them at their starting values rather than let them drift.
  std::vector<bool> moves_landmark(skeleton.NumDofs(), false);
  for (const Landmark& landmark : character.landmarks.landmarks) {
    for (int j = landmark.joint; j >= 0; j = skeleton.joints[j].parent)
      for (const Skeleton::Driver& driver : skeleton.drivers()[j])
        moves_landmark[driver.dof] = true;
  }
  for (int d = 0; d < skeleton.NumDofs(); ++d) {
    if (!moves_landmark[d] &&
        std::find(fixed_dofs_.begin(), fixed_dofs_.end(), d) == fixed_dofs_.end())
      fixed_dofs_.push_back(d);
  }
  std::sort(fixed_dofs_.begin(), fixed_dofs_.end());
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
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(character_.skeleton, result.dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d> vertices;
  if (layer_ && !result.node_euler.empty()) {
    DeformationOutput<double> deformed;
    layer_->Evaluate(world_from_joint, result.node_euler.data(), result.node_translation.data(),
                     nullptr, false, &deformed);
    vertices = std::move(deformed.vertices);
  } else {
    std::vector<RigidTransformd> bones;
    ComputeBoneTransforms(character_.skin, world_from_joint, rest_joint_from_world_, &bones);
    SkinPoints(character_.skin, bones, character_.mesh.vertices, SkinningMethod::kDualQuaternion,
               &vertices);
  }
  for (Eigen::Vector3d& v : vertices) v += result.translation;
  return vertices;
}

MvblFrameResult MvblSolver::SolveFrame(const FrameObservations& observations,
                                       const MvblFrameResult* previous) {
  MvblFrameResult result;
  result.dofs = previous ? previous->dofs : character_.rest_dofs;
  result.translation = previous ? previous->translation : Eigen::Vector3d::Zero();
  if (graph_) {
    result.node_euler = previous && !previous->node_euler.empty()
                            ? previous->node_euler
                            : std::vector<double>(3 * graph_->NumNodes(), 0.0);
    result.node_translation = previous && !previous->node_translation.empty()
                                  ? previous->node_translation
                                  : std::vector<double>(3 * graph_->NumNodes(), 0.0);
  }
  if (options_.pose_stage) SolvePose(observations, previous == nullptr, &result);
  if (options_.deformation_stage && graph_) SolveDeformation(observations, &result);
  if (options_.refinement_iterations > 0 && options_.pose_stage && options_.deformation_stage &&
      graph_)
    SolveRefinement(observations, &result);
  return result;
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
  FrameObservations weighted = observations;
  double best_cost = std::numeric_limits<double>::max();
  MvblFrameResult best = *result;
  for (const Eigen::VectorXd& initial : starts) {
    MvblFrameResult trial = *result;
    trial.dofs = initial;
    weighted.keypoints = observations.keypoints;
    for (int round = 0; round < options_.reweighting_rounds; ++round) {
      FrameEnergy energy(character_, nullptr, rig_, weighted, options_.weights, kPoseTerms);
      std::copy(trial.dofs.data(), trial.dofs.data() + trial.dofs.size(), energy.dofs_block());
      Eigen::Map<Eigen::Vector3d>(energy.translation_block()) = trial.translation;
      if (first_frame && round == 0) {
        // Start t at the closed-form global alignment of the rest landmarks.
        const GlobalAlignment alignment = GlobalAlignment::FromDetections(
            rig_, weighted.keypoints, num_landmarks, kMinKeypointConfidence);
        MvblFrameResult probe = trial;
        probe.translation.setZero();
        Eigen::Map<Eigen::Vector3d>(energy.translation_block()) =
            alignment.Translation(Landmarks(probe));
      }
      if (!fixed_dofs_.empty()) {
        energy.problem().SetManifold(energy.dofs_block(),
                                     new ceres::SubsetManifold(trial.dofs.size(), fixed_dofs_));
      }
      if (options_.dof_prior_weight > 0) {
        const int n = static_cast<int>(trial.dofs.size());
        energy.problem().AddResidualBlock(
            new ceres::NormalPrior(
                std::sqrt(options_.dof_prior_weight) * Eigen::MatrixXd::Identity(n, n), initial),
            nullptr, energy.dofs_block());
      }
      if (round == 0 && &initial == &starts.front()) result->cost_before = energy.CostPerTerm();
      ceres::Solver::Options solver;
      solver.linear_solver_type = ceres::DENSE_QR;
      solver.max_num_iterations = options_.pose_iterations;
      solver.num_threads = 1;
      ceres::Solver::Summary summary;
      ceres::Solve(solver, &energy.problem(), &summary);
      trial.pose_iterations += static_cast<int>(summary.iterations.size());
      trial.dofs = Eigen::Map<const Eigen::VectorXd>(energy.dofs_block(), trial.dofs.size());
      trial.translation = Eigen::Map<const Eigen::Vector3d>(energy.translation_block());
      // Huber weights from the reprojection errors of the original detections.
      const std::vector<Eigen::Vector3d> landmarks = Landmarks(trial);
      double cost = 0;
      for (int c = 0; c < rig_.Size(); ++c) {
        for (int m = 0; m < num_landmarks; ++m) {
          const Eigen::Vector3d& d = observations.keypoints[c][m];
          const double sigma = EffectiveConfidence(d[2]);
          if (sigma == 0.0) continue;
          const double error = (rig_.cameras[c].Project(landmarks[m]) - d.head<2>()).norm();
          const double w = error <= options_.huber_px ? 1.0 : options_.huber_px / error;
          cost += sigma * (error <= options_.huber_px
                               ? error * error
                               : options_.huber_px * (2 * error - options_.huber_px));
          weighted.keypoints[c][m][2] = w * d[2] >= kMinKeypointConfidence ? w * d[2] : 0.0;
        }
      }
      trial.cost_after = energy.CostPerTerm();
      if (round + 1 == options_.reweighting_rounds && cost < best_cost) {
        best_cost = cost;
        best = trial;
        pose_keypoints_ = weighted.keypoints;
      }
    }
  }
  result->dofs = best.dofs;
  result->translation = best.translation;
  result->pose_iterations = best.pose_iterations;
  for (const auto& [term, cost] : best.cost_after) result->cost_after[term] = cost;
  result->pose_seconds = Seconds(start);
}

void MvblSolver::SolveDeformation(const FrameObservations& observations, MvblFrameResult* result) {
  const auto start = std::chrono::steady_clock::now();
  if (observations.distance_fields.size() != static_cast<size_t>(rig_.Size()))
    throw Error("mvbl: the deformation stage needs one mask per camera");
  deformation_observations_ = observations;  // in place: the functors hold its address
  if (!deformation_energy_) {
    deformation_energy_ = std::make_unique<FrameEnergy>(
        character_, graph_, rig_, deformation_observations_, options_.weights, kDeformationTerms);
  }
  FrameEnergy& energy = *deformation_energy_;
  energy.ObservationsChanged();
  LoadParameters(*result, &energy.state());
  for (const auto& [term, cost] : energy.CostPerTerm()) result->cost_before[term] = cost;
  const ceres::Solver::Summary summary =
      SolveSparse(options_.deformation_iterations, &energy.problem());
  result->deformation_iterations = static_cast<int>(summary.iterations.size());
  result->node_euler = energy.state().node_euler;
  result->node_translation = energy.state().node_translation;
  for (const auto& [term, cost] : energy.CostPerTerm()) result->cost_after[term] = cost;
  result->deformation_seconds = Seconds(start);
}

void MvblSolver::SolveRefinement(const FrameObservations& observations, MvblFrameResult* result) {
  const auto start = std::chrono::steady_clock::now();
  refinement_observations_ = observations;  // in place: the functors hold its address
  refinement_observations_.keypoints = pose_keypoints_;
  const int num_dofs = static_cast<int>(result->dofs.size());
  if (!refinement_energy_) {
    LossWeights weights = options_.weights;
    weights.couple_pose = true;
    weights.keypoint = options_.refinement_keypoint_weight;
    refinement_energy_ =
        std::make_unique<FrameEnergy>(character_, graph_, rig_, refinement_observations_, weights,
                                      kPoseTerms | kDeformationTerms);
    FrameEnergy& energy = *refinement_energy_;
    // The DOFs no landmark moves (wrists, fingers, face) are free here: the silhouettes see them,
    // and the prior towards the pose stage's values keeps them from drifting.
    const std::vector<int>& held = prismatic_dofs_;
    if (!held.empty()) {
      energy.problem().SetManifold(energy.dofs_block(), new ceres::SubsetManifold(num_dofs, held));
    }
    for (int d = 0; d < num_dofs; ++d)
      if (!std::binary_search(held.begin(), held.end(), d))
        energy.state().derivative_dofs.push_back(d);
  }
  FrameEnergy& energy = *refinement_energy_;
  energy.ObservationsChanged();
  LoadParameters(*result, &energy.state());
  // The pose stage's prior, now towards its solution.
  if (refinement_prior_) energy.problem().RemoveResidualBlock(refinement_prior_);
  refinement_prior_ = nullptr;
  if (options_.dof_prior_weight > 0) {
    refinement_prior_ = energy.problem().AddResidualBlock(
        new ceres::NormalPrior(
            std::sqrt(options_.dof_prior_weight) * Eigen::MatrixXd::Identity(num_dofs, num_dofs),
            result->dofs),
        nullptr, energy.dofs_block());
  }
  const unsigned all = kDofsGroup | kTranslationGroup | kNodeEulerGroup | kNodeTranslationGroup;
  result->refinement_cost_before = energy.Evaluate(all, nullptr);
  const ceres::Solver::Summary summary =
      SolveSparse(options_.refinement_iterations, &energy.problem());
  result->refinement_iterations = static_cast<int>(summary.iterations.size());
  result->dofs = Eigen::Map<const Eigen::VectorXd>(energy.dofs_block(), num_dofs);
  result->translation = energy.state().translation;
  result->node_euler = energy.state().node_euler;
  result->node_translation = energy.state().node_translation;
  result->refinement_cost_after = energy.Evaluate(all, nullptr);
  for (const auto& [term, cost] : energy.CostPerTerm()) result->cost_after[term] = cost;
  result->refinement_seconds = Seconds(start);
}

}  // namespace deepcap
