#include "solve/levenberg_marquardt.h"

#include <ceres/loss_function.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace deepcap {
namespace {

// Rosenbrock's valley as least squares: r = (10 (y - x^2), 1 - x), minimum 0 at (1, 1).
class Rosenbrock final : public LevenbergMarquardtProblem {
 public:
  Eigen::Vector2d x{-1.2, 1.0};
  int linearizations = 0;

  bool Linearize(bool, double* cost, std::string*) override {
    ++linearizations;
    Eigen::Matrix2d j;
    j << -20 * x[0], 10, -1, 0;
    const Eigen::Vector2d r = Residuals();
    h_ = j.transpose() * j;
    g_ = j.transpose() * r;
    *cost = 0.5 * r.squaredNorm();
    return true;
  }
  bool EvaluateCost(double* cost, std::string*) override {
    *cost = 0.5 * Residuals().squaredNorm();
    return true;
  }
  bool SolveDamped(const Eigen::VectorXd& damping, Eigen::VectorXd* delta, int*) override {
    Eigen::MatrixXd a = h_;
    a.diagonal() += damping;
    *delta = a.ldlt().solve(-g_);
    return true;
  }
  Eigen::VectorXd Diagonal() const override { return h_.diagonal(); }
  const Eigen::VectorXd& Gradient() const override { return g_; }
  void Multiply(const Eigen::VectorXd& v, Eigen::VectorXd* y) const override { *y = h_ * v; }
  double ParameterNorm() const override { return x.norm(); }
  void Move(const Eigen::VectorXd& delta, double sign) override { x += sign * delta; }

 private:
  Eigen::Vector2d Residuals() const { return {10 * (x[1] - x[0] * x[0]), 1 - x[0]}; }
  Eigen::MatrixXd h_;
  Eigen::VectorXd g_;
};

TEST(LevenbergMarquardt, FindsTheMinimumOfRosenbrocksValley) {
  Rosenbrock problem;
  const LevenbergMarquardtSummary summary = SolveLevenbergMarquardt(&problem, {});
  EXPECT_NEAR(problem.x[0], 1.0, 1e-6);
  EXPECT_NEAR(problem.x[1], 1.0, 1e-6);
  EXPECT_NEAR(summary.initial_cost, 12.1, 1e-12);  // r = (-4.4, 2.2) at the start
  EXPECT_LT(summary.final_cost, 1e-12);
  EXPECT_GT(summary.successful_steps, 3);
  // One linearisation at the start and one per accepted step (the last one's when the solve
  // ends on the step's size rather than the cost's change): never one per rejected step.
  EXPECT_GE(problem.linearizations, summary.successful_steps);
  EXPECT_LE(problem.linearizations, summary.successful_steps + 1);
  EXPECT_GT(summary.iterations, summary.successful_steps);  // the valley rejects some steps
}

TEST(LevenbergMarquardt, RejectsStepsFromAHugeTrustRegionAndStopsAtTheIterationLimit) {
  Rosenbrock problem;
  LevenbergMarquardtOptions options;
  options.max_iterations = 3;
  const LevenbergMarquardtSummary summary =
      SolveLevenbergMarquardt(&problem, options, /*initial_radius=*/1e12);
  EXPECT_EQ(summary.iterations, 3);
  EXPECT_LT(summary.successful_steps, 3);  // Gauss-Newton's first step overshoots the valley
  EXPECT_LE(summary.final_cost, summary.initial_cost);
  double cost = 0;
  std::string error;
  ASSERT_TRUE(problem.EvaluateCost(&cost, &error));
  EXPECT_DOUBLE_EQ(cost, summary.final_cost);  // rejected steps were undone
}

// The corrected rows keep the robust cost's gradient, rho' J^T r: with a loss whose rho'' < 0
// (Cauchy: a scaling only) and with rho'' > 0 (the rank-one correction of Triggs et al.).
TEST(CorrectForRobustLoss, GivesTheRobustGradient) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const int rows = 3, width = 4;
  Eigen::Matrix<double, rows, width, Eigen::RowMajor> j;
  for (int i = 0; i < j.size(); ++i) j.data()[i] = n(rng);
  Eigen::Vector3d r(2.0, -1.5, 0.7);
  ceres::CauchyLoss loss(1.0);
  FrameEnergy::BlockJacobian block;
  block.rows = rows;
  block.squared = r.squaredNorm();
  loss.Evaluate(block.squared, block.rho);
  Eigen::Matrix<double, rows, width, Eigen::RowMajor> corrected = j;
  Eigen::Vector3d rc = r;
  CorrectForRobustLoss(block, rows, width, corrected.data(), rc.data());
  const Eigen::Vector4d expected = block.rho[1] * j.transpose() * r;
  EXPECT_LT((corrected.transpose() * rc - expected).norm(), 1e-12 * expected.norm());
  FrameEnergy::BlockJacobian convex = block;
  convex.rho[1] = 0.8, convex.rho[2] = 0.05;
  corrected = j, rc = r;
  CorrectForRobustLoss(convex, rows, width, corrected.data(), rc.data());
  const Eigen::Vector4d expected_convex = convex.rho[1] * j.transpose() * r;
  EXPECT_LT((corrected.transpose() * rc - expected_convex).norm(), 1e-12 * expected_convex.norm());
  EXPECT_GT((corrected - std::sqrt(convex.rho[1]) * j).norm(), 1e-3);  // not a mere scaling
  // Without a loss (rho' = 1, rho'' = 0) nothing changes.
  FrameEnergy::BlockJacobian plain;
  plain.squared = block.squared;
  Eigen::Matrix<double, rows, width, Eigen::RowMajor> same = j;
  Eigen::Vector3d rs = r;
  CorrectForRobustLoss(plain, rows, width, same.data(), rs.data());
  EXPECT_EQ(same, j);
  EXPECT_EQ(rs, r);
}

}  // namespace
}  // namespace deepcap
