#include "solve/dense_pose_solver.h"

#include <ceres/manifold.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "losses/frame_energy.h"
#include "losses/loss_terms.h"
#include "losses/pose_prior_term.h"
#include "solve/ceres_linearization.h"
#include "solve/ddc_scene_fixture.h"

namespace deepcap {
namespace {

// MVBL's pose stage on a DDC frame: detections of the true pose with 3 px of offset, the energy
// (L_kp, L_limit and a DOF prior) started from a perturbed pose; a few DOFs held.
struct Stage {
  std::unique_ptr<FrameEnergy> energy;
  PosePriorTerm* prior = nullptr;
  std::vector<int> held;
};

Stage MakeStage(const testing::DdcFrameScene& scene) {
  FrameState truth(*scene.character, scene.graph.get(), *scene.rig);
  truth.parameters().dofs() = scene.pose;
  const FrameObservations observations = scene.Observe(&truth, 3.0);
  LossLayout layout;
  std::vector<std::unique_ptr<EnergyTerm>> terms = MakeTerms(kPoseTerms, LossWeights(), layout);
  auto prior = std::make_unique<PosePriorTerm>(100.0);
  Stage stage;
  stage.prior = prior.get();
  terms.push_back(std::move(prior));
  stage.energy = std::make_unique<FrameEnergy>(*scene.character, nullptr, *scene.rig, observations,
                                               std::move(terms), StateOptions(layout));
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  Eigen::VectorXd start = scene.pose;
  for (int d = 0; d < start.size(); ++d) start[d] += noise(rng);
  stage.energy->parameters().dofs() = start;
  stage.energy->parameters().translation() = Eigen::Vector3d(20, -10, 15);
  stage.prior->SetTarget(start);
  // The root translation (prismatic) and every fifth DOF held.
  for (int d = 0; d < start.size(); d += 5) stage.held.push_back(d);
  return stage;
}

using DensePoseSolverTest = testing::DdcFrameSceneTest;

// J^T r and J^T J over [free DOFs, t] are those of Ceres' Jacobian of the same problem.
TEST_F(DensePoseSolverTest, NormalEquationsEqualCeresJacobian) {
  Stage stage = MakeStage(*scene_);
  DensePoseSolver solver(stage.energy.get(), stage.held, {});
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
  const double cost = solver.EvaluateNormalEquations(&gradient, &hessian);

  const testing::CeresLinearization ceres = testing::LinearizeWithCeres(
      &stage.energy->problem(), {stage.energy->dofs_block(), stage.energy->translation_block()});
  ASSERT_TRUE(ceres.evaluated);
  EXPECT_NEAR(cost, ceres.cost, 1e-9 * ceres.cost);
  // The free columns: the free DOFs, then t (the last 3).
  const std::vector<int>& free = solver.free_dofs();
  std::vector<int> columns = free;
  const int num_columns = static_cast<int>(ceres.jacobian.cols());
  for (int c = 0; c < 3; ++c) columns.push_back(num_columns - 3 + c);
  ASSERT_EQ(static_cast<int>(columns.size()), gradient.size());
  const Eigen::MatrixXd dense = ceres.jacobian.toDense();
  Eigen::MatrixXd selected(dense.rows(), columns.size());
  Eigen::VectorXd expected_gradient(columns.size());
  for (size_t c = 0; c < columns.size(); ++c) {
    selected.col(c) = dense.col(columns[c]);
    expected_gradient[c] = ceres.gradient[columns[c]];
  }
  const Eigen::MatrixXd expected_hessian = selected.transpose() * selected;
  EXPECT_GT(expected_gradient.norm(), 0.0);
  EXPECT_LT((gradient - expected_gradient).norm(), 1e-9 * expected_gradient.norm());
  EXPECT_LT((hessian - expected_hessian).norm(), 1e-9 * expected_hessian.norm());
}

// The same iteration as Ceres' Levenberg-Marquardt with the held DOFs in a SubsetManifold: the
// same cost and pose at the end, the held DOFs untouched.
TEST_F(DensePoseSolverTest, FollowsCeresWithHeldDofs) {
  Stage reference = MakeStage(*scene_);
  const Eigen::VectorXd start = reference.energy->parameters().dofs();
  reference.energy->problem().SetManifold(
      reference.energy->dofs_block(),
      new ceres::SubsetManifold(static_cast<int>(start.size()), reference.held));
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 50;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &reference.energy->problem(), &summary);

  Stage stage = MakeStage(*scene_);
  DensePoseSolver solver(stage.energy.get(), stage.held, {});
  const LevenbergMarquardtSummary ours = solver.Solve();
  EXPECT_NEAR(ours.initial_cost, summary.initial_cost, 1e-9 * summary.initial_cost);
  EXPECT_LT(ours.final_cost, 0.5 * ours.initial_cost);
  EXPECT_NEAR(ours.final_cost, summary.final_cost, 1e-6 * summary.initial_cost);
  EXPECT_NEAR(ours.final_cost, stage.energy->Evaluate(0, nullptr), 1e-9 * ours.initial_cost);
  // The same landmarks (the cost is flat along some DOF combinations, which the two linear
  // solvers leave in different places).
  stage.energy->state().Update();
  reference.energy->state().Update();
  const std::vector<Eigen::Vector3d>& ours_landmarks = stage.energy->state().landmarks_in_world();
  const std::vector<Eigen::Vector3d>& reference_landmarks =
      reference.energy->state().landmarks_in_world();
  double distance = 0;
  for (size_t m = 0; m < ours_landmarks.size(); ++m)
    distance += (ours_landmarks[m] - reference_landmarks[m]).norm() / ours_landmarks.size();
  EXPECT_LT(distance, 0.5);
  const Eigen::VectorXd dofs = stage.energy->parameters().dofs();
  for (int d : stage.held) EXPECT_EQ(dofs[d], start[d]) << "dof " << d;
  RecordProperty("iterations", std::to_string(ours.iterations) + " (Ceres " +
                                   std::to_string(summary.iterations.size() - 1) + ")");
}

}  // namespace
}  // namespace deepcap
