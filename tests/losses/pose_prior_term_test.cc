#include "losses/pose_prior_term.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "losses/ddc_frame_scene.h"
#include "losses/frame_energy.h"

namespace deepcap {
namespace {

// On the DDC character: cost w/2 ||dofs - target||^2 by hand, its gradient w.r.t. the DOFs
// w (dofs - target) from the energy and from Ceres' GradientChecker, and a target changed in
// place.
TEST(PosePriorTerm, CostAndGradientAsByHand) {
  const testing::DdcFrameScene* scene = testing::DdcFrameScene::Get();
  if (!scene) GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const Character& character = *scene->character;
  std::vector<std::unique_ptr<EnergyTerm>> terms;
  auto prior = std::make_unique<PosePriorTerm>(40.0);
  PosePriorTerm* term = prior.get();
  terms.push_back(std::move(prior));
  FrameObservations observations;
  FrameEnergy energy(character, nullptr, *scene->rig, observations, std::move(terms));
  EXPECT_EQ(term->target(), character.rest_dofs);  // the rest pose until set
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  Eigen::VectorXd target = scene->pose, dofs = scene->pose;
  for (int d = 0; d < dofs.size(); ++d) dofs[d] += 0.1 * n(rng);
  term->SetTarget(target);
  energy.parameters().dofs() = dofs;
  Eigen::VectorXd gradient;
  const double cost = energy.Evaluate(kDofsGroup, &gradient);
  EXPECT_NEAR(cost, 20.0 * (dofs - target).squaredNorm(), 1e-9 * cost);
  EXPECT_LT((gradient - 40.0 * (dofs - target)).norm(), 1e-9 * gradient.norm());
  // In place: the energy is not rebuilt.
  target[0] += 1.0;
  term->SetTarget(target);
  EXPECT_NEAR(energy.Evaluate(kDofsGroup, nullptr), 20.0 * (dofs - target).squaredNorm(), 1e-9);
  EXPECT_THROW(term->SetTarget(Eigen::VectorXd::Zero(3)), Error);
  // The functor's Jacobian.
  ceres::Problem& problem = energy.problem();
  std::vector<ceres::ResidualBlockId> blocks;
  problem.GetResidualBlocks(&blocks);
  ASSERT_EQ(blocks.size(), 1u);
  const ceres::CostFunction* functor = problem.GetCostFunctionForResidualBlock(blocks[0]);
  ceres::NumericDiffOptions numeric;
  const std::vector<const ceres::Manifold*> manifolds(1, nullptr);
  ceres::GradientChecker checker(functor, &manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  const double* parameters[] = {dofs.data()};
  EXPECT_TRUE(checker.Probe(parameters, 1e-7, &results)) << results.error_log;
}

}  // namespace
}  // namespace deepcap
