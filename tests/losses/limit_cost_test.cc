#include "losses/limit_cost.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "core/error.h"
#include "io/character_io.h"
#include "test_data.h"

namespace deepcap {
namespace {

Skeleton ThreeDofs() {
  Skeleton s;
  s.joints.resize(1);
  s.dofs.push_back({"free", false, 0, 0, {{0, 1.0}}});
  s.dofs.push_back({"knee", true, -0.5, 2.0, {{0, 1.0}}});
  s.dofs.push_back({"elbow", true, 0.0, 1.0, {{0, 1.0}}});
  s.Finalize();
  return s;
}

TEST(LimitCost, ResidualSquaredIsPsi) {
  const LimitCost cost(ThreeDofs(), 4.0);
  ASSERT_EQ(cost.num_residuals(), 2);
  EXPECT_EQ(cost.limited_dofs(), (std::vector<int>{1, 2}));
  const auto evaluate = [&](double knee, double elbow, Eigen::Vector2d* r, Eigen::MatrixXd* j) {
    const double x[3] = {100.0, knee, elbow};  // the free DOF never counts
    const double* parameters[1] = {x};
    Eigen::Matrix<double, 2, 3, Eigen::RowMajor> jacobian;
    jacobian.setConstant(7.0);
    double* jacobians[1] = {jacobian.data()};
    ASSERT_TRUE(cost.Evaluate(parameters, r->data(), jacobians));
    *j = jacobian;
  };
  Eigen::Vector2d r;
  Eigen::MatrixXd j;
  evaluate(2.5, -0.25, &r, &j);         // above the knee's upper limit, below the elbow's lower one
  EXPECT_NEAR(r[0], 2.0 * 0.5, 1e-15);  // sqrt(4) (x - hi)
  EXPECT_NEAR(r[1], 2.0 * 0.25, 1e-15);         // sqrt(4) (lo - x)
  EXPECT_NEAR(r[0] * r[0], 4.0 * 0.25, 1e-15);  // weight * Psi
  Eigen::Matrix<double, 2, 3> expected;
  expected << 0, 2, 0, 0, 0, -2;
  EXPECT_EQ(j, Eigen::MatrixXd(expected));
  evaluate(0.3, 0.7, &r, &j);  // inside both
  EXPECT_EQ(r, Eigen::Vector2d::Zero());
  EXPECT_TRUE(j.isZero(0.0));
}

TEST(LimitCost, GradientCheckerOnDdcAtRandomPoints) {
  const std::string path = testing::DdcPath("ddc.character");
  DEEPCAP_REQUIRE_FILE(path);
  const Character character = LoadCharacter(path);
  const Skeleton& skeleton = character.skeleton;
  const LimitCost cost(skeleton, 2.5);
  int limited = 0;
  for (const Dof& dof : skeleton.dofs) limited += dof.has_limits;
  EXPECT_EQ(cost.num_residuals(), limited);
  EXPECT_GT(limited, 20);
  std::mt19937 rng(99);
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  // Ridders' first step is 32 * max(1, |x|) * ridders_relative_initial_step_size (0.32 and more
  // by default): shrink it below 0.04 so that the differences stay on one side of the kinks,
  // which the points keep 0.05 away from.
  ceres::NumericDiffOptions numeric_options;
  numeric_options.ridders_relative_initial_step_size = 1e-4;
  ceres::GradientChecker checker(&cost, no_manifolds, numeric_options);
  double worst = 0.0;
  int outside = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd x(skeleton.NumDofs());
    for (int d = 0; d < x.size(); ++d) {
      const Dof& dof = skeleton.dofs[d];
      const double lo = dof.has_limits ? dof.lower : -1.0, hi = dof.has_limits ? dof.upper : 1.0;
      std::uniform_real_distribution<double> uniform(lo - 0.5, hi + 0.5);
      // Keep away from the kinks, where a finite difference would straddle two pieces.
      do {
        x[d] = uniform(rng);
      } while (std::abs(x[d] - lo) < 0.05 || std::abs(x[d] - hi) < 0.05);
      outside += dof.has_limits && (x[d] < lo || x[d] > hi);
    }
    const double* parameters[1] = {x.data()};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters, 1e-4, &results)) << results.error_log;
    worst = std::max(worst, results.maximum_relative_error);
  }
  EXPECT_LE(worst, 1e-4);
  EXPECT_GT(outside, 20);
  std::ostringstream worst_text;
  worst_text << std::scientific << worst;
  RecordProperty("max_relative_error", worst_text.str());
}

TEST(LimitCost, RejectsInvertedLimits) {
  Skeleton s = ThreeDofs();
  s.dofs[2].lower = 3.0;
  try {
    LimitCost cost(s);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("DOF 'elbow': expected lower <= upper"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace deepcap
