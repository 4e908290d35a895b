#include "solve/node_block_solver.h"

#include <ceres/solver.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/SparseCore>
#include <random>

#include "losses/frame_energy.h"
#include "losses/loss_terms.h"
#include "solve/ceres_linearization.h"
#include "solve/ddc_scene_fixture.h"

namespace deepcap {
namespace {

// MVBL's deformation stage on a DDC frame: the truth has a random small deformation, the
// observations are its masks and detections shifted by 3 px, and the energy starts undeformed.
struct Stage {
  std::unique_ptr<FrameEnergy> energy;
  std::vector<double*> node_blocks;  // A_0, T_0, A_1, T_1, ...: the node-major order
};

Stage MakeStage(const testing::DdcFrameScene& scene) {
  FrameState truth(*scene.character, scene.graph.get(), *scene.rig);
  truth.parameters().dofs() = scene.pose;
  std::mt19937 rng(11);
  std::normal_distribution<double> angle(0.0, 0.02), offset(0.0, 5.0);
  for (int i = 0; i < 3 * scene.graph->NumNodes(); ++i) {
    truth.parameters().node_euler()[i] = angle(rng);
    truth.parameters().node_translation()[i] = offset(rng);
  }
  const FrameObservations observations = scene.Observe(&truth, 3.0);
  LossWeights weights;
  weights.arap = 0.1;
  LossLayout layout;
  layout.silhouette_rows = 4;
  Stage stage;
  stage.energy = std::make_unique<FrameEnergy>(*scene.character, scene.graph.get(), *scene.rig,
                                               observations, weights, kDeformationTerms, layout);
  stage.energy->parameters().dofs() = scene.pose;
  for (int k = 0; k < scene.graph->NumNodes(); ++k) {
    stage.node_blocks.push_back(stage.energy->euler_block(k));
    stage.node_blocks.push_back(stage.energy->node_translation_block(k));
  }
  return stage;
}

Eigen::VectorXd NodeValues(const Stage& stage) {
  Eigen::VectorXd x(3 * stage.node_blocks.size());
  for (size_t b = 0; b < stage.node_blocks.size(); ++b)
    x.segment<3>(3 * b) = Eigen::Map<const Eigen::Vector3d>(stage.node_blocks[b]);
  return x;
}

using NodeBlockSolverTest = testing::DdcFrameSceneTest;

// The assembled normal equations are those of Ceres' own Jacobian of the same problem (robust
// loss corrector included), at a deformed point where every term is active.
TEST_F(NodeBlockSolverTest, NormalEquationsEqualCeresJacobian) {
  Stage stage = MakeStage(*scene_);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double* block : stage.node_blocks)
    for (int j = 0; j < 3; ++j) block[j] += noise(rng);
  NodeBlockSolver solver(stage.energy.get(), {});
  const double cost = solver.EvaluateNormalEquations();

  const testing::CeresLinearization ceres =
      testing::LinearizeWithCeres(&stage.energy->problem(), stage.node_blocks);
  ASSERT_TRUE(ceres.evaluated);
  EXPECT_NEAR(cost, ceres.cost, 1e-9 * ceres.cost);
  const Eigen::VectorXd& g = ceres.gradient;
  ASSERT_EQ(solver.Gradient().size(), g.size());
  EXPECT_LT((solver.Gradient() - g).norm(), 1e-9 * g.norm());
  EXPECT_GT(g.norm(), 0.0);

  // J^T J x for random x, with J from Ceres.
  const Eigen::SparseMatrix<double, Eigen::RowMajor>& j = ceres.jacobian;
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd x(g.size());
    for (int i = 0; i < x.size(); ++i) x[i] = noise(rng);
    const Eigen::VectorXd expected = j.transpose() * (j * x);
    EXPECT_LT((solver.MultiplyNormal(x) - expected).norm(), 1e-9 * expected.norm());
  }
}

// Same iteration as Ceres' Levenberg-Marquardt: with exact steps the cost after each number of
// iterations matches Ceres' SPARSE_NORMAL_CHOLESKY, and conjugate-gradient steps get as far.
TEST_F(NodeBlockSolverTest, FollowsCeresLevenbergMarquardt) {
  for (const int iterations : {1, 4}) {
    Stage ceres_stage = MakeStage(*scene_);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.max_num_iterations = iterations;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &ceres_stage.energy->problem(), &summary);

    Stage exact = MakeStage(*scene_);
    NodeBlockSolverOptions cholesky;
    cholesky.linear_solver = NodeBlockLinearSolver::kCholesky;
    cholesky.max_iterations = iterations;
    const NodeBlockSolverSummary ours = NodeBlockSolver(exact.energy.get(), cholesky).Solve();
    EXPECT_NEAR(ours.initial_cost, summary.initial_cost, 1e-9 * summary.initial_cost);
    EXPECT_LT(ours.final_cost, ours.initial_cost);
    EXPECT_NEAR(ours.final_cost, summary.final_cost, 1e-4 * summary.final_cost) << iterations;
    EXPECT_NEAR(ours.final_cost, exact.energy->Evaluate(0, nullptr), 1e-9 * ours.final_cost);
    EXPECT_LT((NodeValues(exact) - NodeValues(ceres_stage)).norm(),
              1e-3 * NodeValues(ceres_stage).norm());

    Stage cg = MakeStage(*scene_);
    NodeBlockSolverOptions conjugate;
    conjugate.max_iterations = iterations;
    const NodeBlockSolverSummary inexact = NodeBlockSolver(cg.energy.get(), conjugate).Solve();
    EXPECT_GT(inexact.inner_iterations, 0);
    EXPECT_LT(inexact.final_cost, summary.initial_cost);
    EXPECT_NEAR(inexact.final_cost, summary.final_cost, 0.02 * summary.final_cost);
  }
}

// Rejected steps leave the parameters where they were: from a huge first trust region the first
// steps overshoot and are rejected, and the final parameters still give the final cost.
TEST_F(NodeBlockSolverTest, RejectedStepsRestoreTheParameters) {
  Stage stage = MakeStage(*scene_);
  NodeBlockSolverOptions options;
  options.linear_solver = NodeBlockLinearSolver::kCholesky;
  options.initial_trust_region_radius = 1e14;
  options.max_iterations = 6;
  const NodeBlockSolverSummary summary = NodeBlockSolver(stage.energy.get(), options).Solve();
  EXPECT_LT(summary.successful_steps, summary.iterations);
  EXPECT_LE(summary.final_cost, summary.initial_cost);
  EXPECT_NEAR(stage.energy->Evaluate(0, nullptr), summary.final_cost, 1e-9 * summary.final_cost);
}

}  // namespace
}  // namespace deepcap
