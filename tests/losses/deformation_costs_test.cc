// Silhouette, keypoint-graph and ARAP functors and the frame energy, on the DDC character in the
// synthetic 14-camera ring.
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <thread>

#include "losses/arap_cost.h"
#include "losses/ddc_frame_scene.h"
#include "losses/frame_energy.h"
#include "losses/keypoint_graph_cost.h"
#include "losses/silhouette_cost.h"
#include "render/rasterizer.h"
#include "synthetic_rig.h"
#include "test_data.h"

namespace deepcap {
namespace {

constexpr double kHalf = 0.5;  // a landmark weight lambda

class DeformationCostsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = testing::DdcFrameScene::Get();
    if (!scene_) return;
    character_ = scene_->character.get();
    graph_ = scene_->graph.get();
    pose_ = &scene_->pose;
    rig_ = scene_->rig.get();
  }
  void SetUp() override {
    if (!character_) GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  }

  // Observations of the model at `truth` (masks, detections), with masks shifted by `shift_px`.
  FrameObservations Observe(FrameState* truth, double shift_px = 0.0) const {
    return scene_->Observe(truth, shift_px);
  }

  // A silhouette functor's parameter blocks for a vertex: A_k, T_k of its nodes.
  static std::vector<const double*> VertexParameters(const FrameState& state, int vertex) {
    std::vector<const double*> parameters;
    for (int e = graph_->vertex_begin[vertex]; e < graph_->vertex_begin[vertex + 1]; ++e) {
      parameters.push_back(state.parameters().euler_block(graph_->vertex_node[e]));
      parameters.push_back(state.parameters().node_translation_block(graph_->vertex_node[e]));
    }
    return parameters;
  }

  // A state at the test pose with a deformation drawn by Randomize (none without `rng`).
  std::unique_ptr<FrameState> PosedState(std::mt19937* rng, double angle, double mm) const {
    auto state = std::make_unique<FrameState>(*character_, graph_, *rig_);
    state->parameters().dofs() = *pose_;
    if (rng) Randomize(rng, angle, mm, state.get());
    return state;
  }

  static void Randomize(std::mt19937* rng, double angle, double mm, FrameState* state) {
    std::normal_distribution<double> n;
    for (double& a : state->parameters().node_euler()) a = angle * n(*rng);
    for (double& t : state->parameters().node_translation()) t = mm * n(*rng);
  }

  static const testing::DdcFrameScene* scene_;
  static const Character* character_;
  static const EmbeddedGraph* graph_;
  static const Eigen::VectorXd* pose_;
  static const Rig* rig_;
};

const testing::DdcFrameScene* DeformationCostsTest::scene_ = nullptr;
const Character* DeformationCostsTest::character_ = nullptr;
const EmbeddedGraph* DeformationCostsTest::graph_ = nullptr;
const Eigen::VectorXd* DeformationCostsTest::pose_ = nullptr;
const Rig* DeformationCostsTest::rig_ = nullptr;

// A_0..A_{K-1}, T_0..T_{K-1}: the blocks of a gradient over kDeformationGroups, in its order.
std::vector<double*> DeformationBlocks(FrameEnergy* energy) {
  std::vector<double*> blocks;
  const int nodes = energy->parameters().NumNodes();
  for (int k = 0; k < nodes; ++k) blocks.push_back(energy->euler_block(k));
  for (int k = 0; k < nodes; ++k) blocks.push_back(energy->node_translation_block(k));
  return blocks;
}

std::vector<const ceres::Manifold*> NoManifolds(const ceres::CostFunction& cost) {
  return std::vector<const ceres::Manifold*>(cost.parameter_block_sizes().size(), nullptr);
}

TEST_F(DeformationCostsTest, SilhouetteGradientCheckerAtRandomPoints) {
  std::mt19937 rng(21);
  const std::unique_ptr<FrameState> truth = PosedState(&rng, 0.05, 8.0);
  const FrameObservations observations = Observe(truth.get(), 6.0);
  FrameState state(*character_, graph_, *rig_);
  state.parameters().dofs() = *pose_;
  // GradientChecker differentiates with Ridders' method from 1% of the parameter: far enough to
  // cross pixel cells of the piecewise-bilinear distance field. Start it well inside a cell.
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-6;
  int checked = 0;
  for (int point = 0; point < 20; ++point) {
    Randomize(&rng, 0.05, 8.0, &state);
    state.Update();
    // A vertex on the boundary of some camera at this point.
    std::uniform_int_distribution<int> camera(0, rig_->Size() - 1);
    const std::vector<int>& boundary = state.boundary(camera(rng));
    ASSERT_FALSE(boundary.empty());
    const int vertex = boundary[std::uniform_int_distribution<int>(0, boundary.size() - 1)(rng)];
    SilhouetteCost cost(state, observations, vertex, 2.0);
    const std::vector<const double*> parameters = VertexParameters(state, vertex);
    const std::vector<const ceres::Manifold*> manifolds = NoManifolds(cost);
    ceres::GradientChecker checker(&cost, &manifolds, numeric);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters.data(), 1e-4, &results))
        << "vertex " << vertex << ": " << results.error_log;
    double magnitude = 0;
    for (int c = 0; c < rig_->Size(); ++c) magnitude += std::abs(results.residuals[c]);
    checked += magnitude > 0;
  }
  EXPECT_GE(checked, 15);  // most probes have a non-zero pull
}

TEST_F(DeformationCostsTest, CompactSilhouetteRowsKeepCostAndGradient) {
  std::mt19937 rng(26);
  const std::unique_ptr<FrameState> truth = PosedState(&rng, 0.05, 8.0);
  const FrameObservations observations = Observe(truth.get(), 6.0);
  FrameState state(*character_, graph_, *rig_);
  state.parameters().dofs() = *pose_;
  Randomize(&rng, 0.05, 8.0, &state);
  state.Update();
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-6;
  int overflowed = 0, checked = 0;
  for (int vertex = 0; vertex < character_->mesh.NumVertices(); vertex += 7) {
    int cameras = 0;
    for (int c = 0; c < rig_->Size(); ++c) cameras += state.IsBoundary(c, vertex);
    if (cameras < 2) continue;
    const std::vector<const double*> parameters = VertexParameters(state, vertex);
    const int blocks = static_cast<int>(parameters.size());
    // Cost and gradient (J^T r per block) of a functor at the state.
    auto cost_and_gradient = [&](const SilhouetteCost& cost, Eigen::VectorXd* gradient) {
      const int rows = cost.num_residuals();
      std::vector<double> r(rows);
      std::vector<std::vector<double>> j(blocks, std::vector<double>(3 * rows));
      std::vector<double*> jacobians;
      for (auto& block : j) jacobians.push_back(block.data());
      cost.Evaluate(parameters.data(), r.data(), jacobians.data());
      gradient->setZero(3 * blocks);
      double total = 0;
      for (int row = 0; row < rows; ++row) {
        total += r[row] * r[row];
        for (int b = 0; b < blocks; ++b)
          for (int k = 0; k < 3; ++k) (*gradient)[3 * b + k] += j[b][3 * row + k] * r[row];
      }
      return total;
    };
    const SilhouetteCost full(state, observations, vertex, 2.0);
    Eigen::VectorXd full_gradient, compact_gradient;
    const double full_cost = cost_and_gradient(full, &full_gradient);
    // One row forces the root-sum-square overflow; four is the MVBL's layout.
    for (int rows : {1, 4}) {
      const SilhouetteCost compact(state, observations, vertex, 2.0, 1.0, rows);
      ASSERT_EQ(compact.num_residuals(), rows);
      EXPECT_NEAR(cost_and_gradient(compact, &compact_gradient), full_cost,
                  1e-9 * std::max(1.0, full_cost));
      EXPECT_LT((compact_gradient - full_gradient).norm(),
                1e-9 * std::max(1.0, full_gradient.norm()));
      overflowed += rows < cameras;
      // The exact match above is the real check; the numeric one confirms it independently on a
      // few vertices, at the 1e-3 that Ridders' steps across the bilinear field's cells allow.
      if (full_cost > 0 && checked++ < 20) {
        const std::vector<const ceres::Manifold*> manifolds = NoManifolds(compact);
        ceres::GradientChecker checker(&compact, &manifolds, numeric);
        ceres::GradientChecker::ProbeResults results;
        EXPECT_TRUE(checker.Probe(parameters.data(), 1e-3, &results))
            << "vertex " << vertex << ", " << rows << " rows: " << results.error_log;
      }
    }
  }
  EXPECT_GT(overflowed, 50);
  EXPECT_GE(checked, 20);
}

TEST_F(DeformationCostsTest, CostPerTermSumsToTheTotalInBothSilhouetteLayouts) {
  std::mt19937 rng(27);
  const std::unique_ptr<FrameState> truth = PosedState(&rng, 0.03, 5.0);
  const FrameObservations observations = Observe(truth.get(), 5.0);
  std::vector<double> euler(3 * graph_->NumNodes()), translation(3 * graph_->NumNodes());
  std::normal_distribution<double> n;
  for (double& a : euler) a = 0.05 * n(rng);
  for (double& t : translation) t = 5.0 * n(rng);
  std::map<std::string, double> full;
  for (int rows : {0, 4}) {
    LossWeights weights;
    weights.arap = 0.5;  // a non-unit weight and the soft-L1 loss inside the per-term sums
    LossLayout layout;
    layout.silhouette_rows = rows;
    FrameEnergy energy(*character_, graph_, *rig_, observations, weights, kDeformationTerms,
                       layout);
    energy.state().parameters().dofs() = *pose_;
    std::copy(euler.begin(), euler.end(), energy.state().parameters().node_euler().begin());
    std::copy(translation.begin(), translation.end(),
              energy.state().parameters().node_translation().begin());
    const std::map<std::string, double> costs = energy.CostPerTerm();
    ASSERT_EQ(costs.size(), 3u);
    double sum = 0;
    for (const auto& [term, cost] : costs) {
      EXPECT_GT(cost, 0.0) << "term " << term;
      sum += cost;
    }
    const double total = energy.Evaluate(kNodeEulerGroup | kNodeTranslationGroup, nullptr);
    EXPECT_NEAR(sum, total, 1e-9 * total);
    if (rows == 0) {
      full = costs;
    } else {
      for (const auto& [term, cost] : costs) EXPECT_NEAR(cost, full[term], 1e-9 * full[term]);
    }
  }
}

// The joint refinement's functors: their DOF and t Jacobians (from the state's node skinning
// derivatives, forward-mode Jets) against central differences of the whole model (FK, DQS of the
// nodes, deformation, projection), and their A, T Jacobians against the pose-free functors.
TEST_F(DeformationCostsTest, PoseCoupledJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(28);
  const std::unique_ptr<FrameState> truth = PosedState(&rng, 0.03, 5.0);
  const FrameObservations observations = Observe(truth.get(), 4.0);
  FrameState state(*character_, graph_, *rig_);
  state.parameters().dofs() = *pose_;
  Randomize(&rng, 0.03, 5.0, &state);
  ModelNeeds needs = state.needs();
  needs.pose_derivatives = true;
  state.SetNeeds(needs);
  state.Update();
  state.UpdatePoseDerivatives();
  const int num_dofs = static_cast<int>(state.NumDofs());
  // Residuals of `cost` at the state's current point.
  auto residuals_of = [&](const ceres::CostFunction& cost, const std::vector<const double*>& p) {
    std::vector<double> r(cost.num_residuals());
    cost.Evaluate(p.data(), r.data(), nullptr);
    return Eigen::Map<Eigen::VectorXd>(r.data(), r.size()).eval();
  };
  // Central difference of the residuals w.r.t. one state value (a DOF or a component of t).
  auto central = [&](const ceres::CostFunction& cost, const std::vector<const double*>& p,
                     double* value) {
    const double h = 1e-6, saved = *value;
    *value = saved + h;
    state.Update();
    const Eigen::VectorXd plus = residuals_of(cost, p);
    *value = saved - h;
    state.Update();
    const Eigen::VectorXd minus = residuals_of(cost, p);
    *value = saved;
    state.Update();
    return ((plus - minus) / (2 * h)).eval();
  };
  // Compares the DOF and t Jacobians of `cost` (blocks `dofs_block`, `dofs_block` + 1).
  int compared = 0;
  auto check = [&](const ceres::CostFunction& cost, const std::vector<const double*>& p,
                   int dofs_block, const std::string& what) {
    const int rows = cost.num_residuals();
    std::vector<std::vector<double>> j(p.size());
    std::vector<double*> jacobians;
    for (size_t b = 0; b < p.size(); ++b) {
      j[b].resize(rows * cost.parameter_block_sizes()[b]);
      jacobians.push_back(j[b].data());
    }
    std::vector<double> r(rows);
    state.UpdatePoseDerivatives();
    cost.Evaluate(p.data(), r.data(), jacobians.data());
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const Eigen::Map<RowMajor> dofs_jacobian(j[dofs_block].data(), rows, num_dofs);
    const Eigen::Map<RowMajor> t_jacobian(j[dofs_block + 1].data(), rows, 3);
    // DOFs that move the point (a non-zero analytic column), else any.
    std::vector<int> moving;
    for (int d = 0; d < num_dofs; ++d)
      if (dofs_jacobian.col(d).norm() > 0) moving.push_back(d);
    for (int probe = 0; probe < 4; ++probe) {
      const int d = moving.empty()
                        ? std::uniform_int_distribution<int>(0, num_dofs - 1)(rng)
                        : moving[std::uniform_int_distribution<int>(0, moving.size() - 1)(rng)];
      const Eigen::VectorXd fd = central(cost, p, &state.parameters().dofs()[d]);
      EXPECT_LT((fd - dofs_jacobian.col(d)).norm(), 1e-4 * std::max(1.0, fd.norm()))
          << what << ", DOF " << d;
      compared += fd.norm() > 0;
    }
    for (int c = 0; c < 3; ++c) {
      const Eigen::VectorXd fd = central(cost, p, &state.parameters().translation_block()[c]);
      EXPECT_LT((fd - t_jacobian.col(c)).norm(), 1e-4 * std::max(1.0, fd.norm()))
          << what << ", t" << c;
    }
    return j;
  };
  const std::vector<int>& boundary = state.boundary(2);
  ASSERT_GT(boundary.size(), 50u);
  for (size_t n = 0; n < 5; ++n) {
    const int vertex = boundary[n * boundary.size() / 5];
    std::vector<const double*> p = VertexParameters(state, vertex);
    const int dofs_block = static_cast<int>(p.size());
    p.push_back(state.parameters().dofs_block());
    p.push_back(state.parameters().translation_block());
    const SilhouetteCost cost(state, observations, vertex, 2.0, 1.0, 4, /*with_pose=*/true);
    const auto j = check(cost, p, dofs_block, "silhouette vertex " + std::to_string(vertex));
    // The A, T blocks agree with the pose-free functor's.
    const SilhouetteCost plain(state, observations, vertex, 2.0, 1.0, 4);
    std::vector<std::vector<double>> jp(dofs_block, std::vector<double>(12));
    std::vector<double*> jacobians;
    for (auto& b : jp) jacobians.push_back(b.data());
    std::vector<double> r(4);
    plain.Evaluate(p.data(), r.data(), jacobians.data());
    for (int b = 0; b < dofs_block; ++b)
      for (int i = 0; i < 12; ++i) EXPECT_NEAR(jp[b][i], j[b][i], 1e-12);
  }
  for (int m = 0; m < character_->landmarks.Size(); m += 7) {
    const int g = graph_->landmark_node[m];
    const std::unique_ptr<ceres::CostFunction> cost =
        MakeKeypointGraphCost(state, observations, m, 1.5, &kHalf, /*with_pose=*/true);
    const std::vector<const double*> p = {
        &state.parameters().node_euler()[3 * g], &state.parameters().node_translation()[3 * g],
        state.parameters().dofs_block(), state.parameters().translation_block()};
    check(*cost, p, 2, "keypoint graph " + std::to_string(m));
    const std::unique_ptr<ceres::CostFunction> plain =
        MakeKeypointGraphCost(state, observations, m, 1.5, &kHalf);
    EXPECT_LT((residuals_of(*cost, p) - residuals_of(*plain, p)).norm(), 1e-9);
  }
  EXPECT_GE(compared, 25);  // the probed DOFs move the probed points
}

TEST_F(DeformationCostsTest, DataToModelPullIsExactAndMatchesItsJacobian) {
  std::mt19937 rng(25);
  const std::unique_ptr<FrameState> truth = PosedState(nullptr, 0.0, 0.0);
  FrameObservations observations = Observe(truth.get(), 8.0);
  Rasterizer rasterizer;
  for (int c = 0; c < rig_->Size(); ++c) {
    std::vector<Eigen::Vector2d> projected = truth->projected(c);
    for (Eigen::Vector2d& p : projected) p.x() += 8.0;
    cv::Mat coverage;
    rasterizer.RenderCoverage(rig_->cameras[c], character_->mesh.faces, projected, &coverage);
    observations.contours.push_back(MaskContourPixels(coverage));
  }
  FrameState state(*character_, graph_, *rig_);
  state.parameters().dofs() = *pose_;
  ModelNeeds needs = state.needs();
  needs.contour_pulls = true;
  state.SetNeeds(needs);
  state.SetContours(&observations.contours);
  Randomize(&rng, 0.02, 3.0, &state);
  state.Update();
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-6;
  const int c = 3;
  int probes = 0;
  for (int vertex : state.boundary(c)) {
    const ContourPull* pull = state.Pull(c, vertex);
    if (!pull || probes >= 5) continue;
    ++probes;
    // Brute force: the contour pixels whose nearest boundary vertex (within 30 px) is this one.
    double expected = 0;
    for (const Eigen::Vector2d& p : observations.contours[c]) {
      int best = -1;
      double best_d2 = 900.0;
      for (int i : state.boundary(c)) {
        const double d2 = (state.projected(c)[i] - p).squaredNorm();
        if (d2 <= best_d2) best_d2 = d2, best = i;
      }
      if (best == vertex) expected += (state.projected(c)[vertex] - p).squaredNorm() / 900.0;
    }
    SilhouetteCost cost(state, observations, vertex, 1.0, 2.0);
    const std::vector<const double*> parameters = VertexParameters(state, vertex);
    std::vector<double> residuals(cost.num_residuals());
    cost.Evaluate(parameters.data(), residuals.data(), nullptr);
    const double pull_cost = residuals[4 * c + 1] * residuals[4 * c + 1] +
                             residuals[4 * c + 2] * residuals[4 * c + 2] +
                             residuals[4 * c + 3] * residuals[4 * c + 3];
    EXPECT_NEAR(pull_cost, 2.0 * expected, 1e-6 * std::max(1.0, expected));
    // The pull's Jacobian has entries near 1e-6 where the small-step numeric derivative is at
    // its noise floor (absolute errors ~1e-10), hence 1e-3 rather than 1e-4 here.
    const std::vector<const ceres::Manifold*> manifolds = NoManifolds(cost);
    ceres::GradientChecker checker(&cost, &manifolds, numeric);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters.data(), 1e-3, &results)) << results.error_log;
  }
  EXPECT_EQ(probes, 5);
}

TEST_F(DeformationCostsTest, KeypointGraphAndArapGradientCheckerAtRandomPoints) {
  std::mt19937 rng(22);
  const std::unique_ptr<FrameState> truth = PosedState(nullptr, 0.0, 0.0);
  const FrameObservations observations = Observe(truth.get(), 4.0);
  FrameState state(*character_, graph_, *rig_);
  state.parameters().dofs() = *pose_;
  state.Update();
  ceres::NumericDiffOptions numeric;
  for (int point = 0; point < 20; ++point) {
    Randomize(&rng, 0.2, 20.0, &state);
    const int m = point % character_->landmarks.Size();
    const std::unique_ptr<ceres::CostFunction> kpg =
        MakeKeypointGraphCost(state, observations, m, 1.5, &kHalf);
    const int g = graph_->landmark_node[m];
    const double* kpg_parameters[2] = {&state.parameters().node_euler()[3 * g],
                                       &state.parameters().node_translation()[3 * g]};
    const std::vector<const ceres::Manifold*> manifolds = NoManifolds(*kpg);
    ceres::GradientChecker kpg_checker(kpg.get(), &manifolds, numeric);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(kpg_checker.Probe(kpg_parameters, 1e-6, &results)) << results.error_log;

    const int e = std::uniform_int_distribution<int>(0, graph_->NumEdges() - 1)(rng);
    const int k = graph_->edges[e][0], l = graph_->edges[e][1];
    const std::unique_ptr<ceres::CostFunction> arap = MakeArapCost(*graph_, k, l);
    const double* arap_parameters[3] = {&state.parameters().node_euler()[3 * k],
                                        &state.parameters().node_translation()[3 * k],
                                        &state.parameters().node_translation()[3 * l]};
    const std::vector<const ceres::Manifold*> arap_manifolds = NoManifolds(*arap);
    ceres::GradientChecker arap_checker(arap.get(), &arap_manifolds, numeric);
    EXPECT_TRUE(arap_checker.Probe(arap_parameters, 1e-6, &results)) << results.error_log;
  }
}

TEST_F(DeformationCostsTest, ArapIsZeroForARigidMotionOfAllNodes) {
  const Eigen::Vector3d euler(0.2, -0.4, 0.6), t(30, 0, -12);
  const Eigen::Matrix3d r = EulerZYXToRotationMatrix(euler.data());
  for (int e = 0; e < 10; ++e) {
    const int k = graph_->edges[e][0], l = graph_->edges[e][1];
    const Eigen::Vector3d tk = t + r * graph_->node_position[k] - graph_->node_position[k];
    const Eigen::Vector3d tl = t + r * graph_->node_position[l] - graph_->node_position[l];
    const double* parameters[3] = {euler.data(), tk.data(), tl.data()};
    double residual[3];
    MakeArapCost(*graph_, k, l)->Evaluate(parameters, residual, nullptr);
    EXPECT_LT(Eigen::Map<Eigen::Vector3d>(residual).norm(), 1e-9);
  }
}

TEST_F(DeformationCostsTest, SilhouetteIsSmallAtTheTruthAndDecreasesAlongItsGradient) {
  std::mt19937 rng(23);
  const std::unique_ptr<FrameState> truth = PosedState(&rng, 0.03, 5.0);
  auto mean_pull = [&](const FrameObservations& observations) {
    FrameState state(*character_, graph_, *rig_);
    state.parameters().dofs() = truth->parameters().dofs();
    state.parameters().node_euler() = truth->parameters().node_euler();
    state.parameters().node_translation() = truth->parameters().node_translation();
    state.Update();
    double total = 0;
    int count = 0;
    for (int c = 0; c < rig_->Size(); ++c) {
      for (int i : state.boundary(c)) {
        total += std::abs(observations.distance_fields[c].Value(state.projected(c)[i]));
        ++count;
      }
    }
    return total / count;
  };
  EXPECT_LT(mean_pull(Observe(truth.get())), 1.0);        // px: the contour is within a pixel
  EXPECT_GT(mean_pull(Observe(truth.get(), 10.0)), 5.0);  // a shifted mask pulls

  // Cost decreases along the negative gradient (w.r.t. A and T) from a perturbed state.
  const FrameObservations observations = Observe(truth.get());
  FrameEnergy energy(*character_, graph_, *rig_, observations, LossWeights(), kSilhouetteTerm);
  energy.state().parameters().dofs() = truth->parameters().dofs();
  energy.state().parameters().node_euler() = truth->parameters().node_euler();
  energy.state().parameters().node_translation() = truth->parameters().node_translation();
  for (double& t : energy.state().parameters().node_translation()) t += 6.0;
  Eigen::VectorXd gradient;
  const unsigned groups = kNodeEulerGroup | kNodeTranslationGroup;
  const double cost = energy.Evaluate(groups, &gradient);
  ASSERT_EQ(gradient.size(), 6 * graph_->NumNodes());
  ASSERT_GT(gradient.norm(), 0.0);
  const std::vector<double*> blocks = DeformationBlocks(&energy);
  const double step = 1e-3 / gradient.cwiseAbs().maxCoeff();
  for (size_t b = 0; b < blocks.size(); ++b)
    for (int c = 0; c < 3; ++c) blocks[b][c] -= step * gradient[3 * b + c];
  EXPECT_LT(energy.Evaluate(groups, nullptr), cost);
}

TEST_F(DeformationCostsTest, FrameEnergyGradientMatchesFiniteDifferencesAndBatchesInParallel) {
  std::mt19937 rng(24);
  const std::unique_ptr<FrameState> truth = PosedState(&rng, 0.03, 5.0);
  const FrameObservations observations = Observe(truth.get(), 3.0);
  const unsigned terms = kKeypointGraphTerm | kArapTerm;  // smooth terms: exact finite differences
  auto make = [&](std::vector<double> euler) {
    auto energy = std::make_unique<FrameEnergy>(*character_, graph_, *rig_, observations,
                                                LossWeights(), terms);
    energy->state().parameters().dofs() = truth->parameters().dofs();
    // Write into the state's storage: the problem's parameter blocks point at it.
    std::copy(euler.begin(), euler.end(), energy->state().parameters().node_euler().begin());
    return energy;
  };
  std::vector<double> euler(3 * graph_->NumNodes());
  std::normal_distribution<double> n;
  for (double& a : euler) a = 0.1 * n(rng);
  auto energy = make(euler);
  Eigen::VectorXd gradient;
  const unsigned groups = kNodeEulerGroup | kNodeTranslationGroup;
  energy->Evaluate(groups, &gradient);
  const std::vector<double*> blocks = DeformationBlocks(energy.get());
  for (int probe = 0; probe < 10; ++probe) {
    const int b = graph_->landmark_node[probe] + (probe % 2) * graph_->NumNodes();
    const int c = probe % 3;
    const double h = 1e-5, saved = blocks[b][c];
    blocks[b][c] = saved + h;
    const double plus = energy->Evaluate(groups, nullptr);
    blocks[b][c] = saved - h;
    const double minus = energy->Evaluate(groups, nullptr);
    blocks[b][c] = saved;
    EXPECT_NEAR(gradient[3 * b + c], (plus - minus) / (2 * h),
                1e-5 * std::max(1.0, std::abs(gradient[3 * b + c])));
  }
  // Two frames evaluated on two threads give the sequential answers.
  auto other = make(std::vector<double>(3 * graph_->NumNodes(), 0.02));
  const double a_sequential = energy->Evaluate(groups, nullptr);
  const double b_sequential = other->Evaluate(groups, nullptr);
  double a_parallel = 0, b_parallel = 0;
  std::thread ta([&] { a_parallel = energy->Evaluate(groups, nullptr); });
  std::thread tb([&] { b_parallel = other->Evaluate(groups, nullptr); });
  ta.join();
  tb.join();
  EXPECT_DOUBLE_EQ(a_parallel, a_sequential);
  EXPECT_DOUBLE_EQ(b_parallel, b_sequential);
}

}  // namespace
}  // namespace deepcap
