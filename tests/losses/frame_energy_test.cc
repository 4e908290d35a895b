// The frame energy over all five terms and the pose prior, in the MVBL's three configurations
// (pose stage, deformation stage, joint refinement) and the two training modes (PoseNet: L_kp in
// global-alignment mode with world_from_model = R_c'^T plus L_limit; DefNet: L_sil + L_kpg +
// L_arap at a given pose), on the DDC character in the 14-camera ring.
#include "losses/frame_energy.h"

#include <ceres/problem.h>
#include <ceres/sized_cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "losses/allocation_counter.h"
#include "losses/ddc_frame_scene.h"
#include "losses/energy_pool.h"
#include "losses/keypoint_scene.h"
#include "losses/pose_prior_term.h"
#include "losses/silhouette_term.h"

namespace deepcap {
namespace {

// A term defined outside the library: pulls t towards a point, cost w/2 ||t - target||^2.
class ToyTerm final : public EnergyTerm {
 public:
  ToyTerm(double weight, const Eigen::Vector3d& target) : weight_(weight), target_(target) {}
  const char* name() const override { return "toy"; }
  unsigned parameter_groups() const override { return kTranslationGroup; }
  void AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) override;

 private:
  struct Cost final : ceres::SizedCostFunction<3, 3> {
    explicit Cost(const ToyTerm* term) : term(term) {}
    bool Evaluate(double const* const* p, double* r, double** j) const override {
      const double s = std::sqrt(term->weight_);
      for (int i = 0; i < 3; ++i) r[i] = s * (p[0][i] - term->target_[i]);
      if (j && j[0]) {
        Eigen::Map<Eigen::Matrix3d> jacobian(j[0]);
        jacobian = s * Eigen::Matrix3d::Identity();
      }
      return true;
    }
    const ToyTerm* term;
  };
  double weight_;
  Eigen::Vector3d target_;
};

void ToyTerm::AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) {
  sink->Add(std::make_unique<Cost>(this), nullptr,
            {context.state.parameters().translation_block()});
}

class FrameEnergyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = testing::DdcFrameScene::Get();
    if (!scene_) GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  }
  const Character& character() const { return *scene_->character; }
  const EmbeddedGraph* graph() const { return scene_->graph.get(); }
  const Rig& rig() const { return *scene_->rig; }

  // A deformed truth at the scene's pose, seen from the ring: with world_from_model = R_c^T of
  // camera `input_camera` (-1: identity) and t bringing the body back to the ring's centre.
  FrameObservations Sample(std::mt19937* rng, int input_camera, double shift_px,
                           Eigen::Vector3d* translation = nullptr) const {
    FrameState truth(character(), graph(), rig());
    truth.parameters().dofs() = scene_->pose;
    truth.Update();
    const Eigen::Vector3d centre = testing::Centroid(truth.vertices_in_world());
    RigidTransformd world_from_model;
    if (input_camera >= 0) world_from_model = ModelFrameOfCamera(rig().cameras[input_camera]);
    truth.SetWorldFromModel(world_from_model);
    std::normal_distribution<double> n;
    for (double& a : truth.parameters().node_euler()) a = 0.03 * n(*rng);
    for (double& t : truth.parameters().node_translation()) t = 5.0 * n(*rng);
    truth.Update();
    truth.parameters().translation() = centre - testing::Centroid(truth.vertices_in_world());
    if (translation) *translation = truth.parameters().translation();
    FrameObservations observations = scene_->Observe(&truth, shift_px);
    observations.world_from_model = world_from_model;
    observations.input_camera = input_camera;
    return observations;
  }

  // Writes a perturbation of the truth's pose into `energy`: DOFs (not the prismatic ones, which
  // are bone scales here), t, A and T.
  void Perturb(std::mt19937* rng, const Eigen::Vector3d& translation, FrameEnergy* energy) const {
    std::normal_distribution<double> n;
    FrameParameters& p = energy->parameters();
    p.dofs() = scene_->pose;
    for (int d = 0; d < p.NumDofs(); ++d)
      if (character().skeleton.dofs[d].has_limits || d < 6) p.dofs()[d] += 0.02 * n(*rng);
    p.translation() = translation + Eigen::Vector3d(3 * n(*rng), 3 * n(*rng), 3 * n(*rng));
    for (double& a : p.node_euler()) a = 0.03 * n(*rng);
    for (double& t : p.node_translation()) t = 5.0 * n(*rng);
  }

  // All five terms coupled to the pose, as the joint refinement builds them, and the DOF prior.
  std::unique_ptr<FrameEnergy> JointEnergy(const FrameObservations& observations) const {
    LossLayout layout;
    layout.couple_pose = true;
    std::vector<std::unique_ptr<EnergyTerm>> terms =
        MakeTerms(kPoseTerms | kDeformationTerms, LossWeights(), layout);
    auto prior = std::make_unique<PosePriorTerm>(100.0);
    prior->SetTarget(scene_->pose);
    terms.push_back(std::move(prior));
    return std::make_unique<FrameEnergy>(character(), graph(), rig(), observations,
                                         std::move(terms), StateOptions(layout));
  }

  // The value behind entry i of a gradient over `groups` (FrameParameters' layout).
  static double* ValueAt(FrameParameters* p, unsigned groups, int i) {
    for (ParameterGroup g :
         {kDofsGroup, kTranslationGroup, kNodeEulerGroup, kNodeTranslationGroup}) {
      const int size = p->GroupsSize(g);
      if (!(groups & g)) continue;
      if (i < size) {
        if (g == kDofsGroup) return p->dofs_block() + i;
        if (g == kTranslationGroup) return p->translation_block() + i;
        if (g == kNodeEulerGroup) return p->euler_block(0) + i;
        return p->node_translation_block(0) + i;
      }
      i -= size;
    }
    return nullptr;
  }

  // Evaluate's gradient against central differences of Evaluate's cost at `entries` (plus
  // `random` entries drawn from the whole gradient); returns the number checked.
  static int ExpectGradientMatches(FrameEnergy* energy, unsigned groups, std::vector<int> entries,
                                   int random, std::mt19937* rng) {
    Eigen::VectorXd gradient;
    const double cost = energy->Evaluate(groups, &gradient);
    EXPECT_GT(cost, 0.0);
    EXPECT_EQ(gradient.size(), energy->parameters().GroupsSize(groups));
    std::uniform_int_distribution<int> pick(0, static_cast<int>(gradient.size()) - 1);
    for (int r = 0; r < random; ++r) entries.push_back(pick(*rng));
    int nonzero = 0;
    for (int i : entries) {
      double* value = ValueAt(&energy->parameters(), groups, i);
      // The pose moves every vertex: a larger step would move some across the pixel rounding
      // that decides the boundary sets, a jump no derivative sees.
      const bool pose = i < energy->parameters().GroupsSize(groups & kPoseGroups);
      const double saved = *value, h = (pose ? 1e-9 : 1e-6) * std::max(1.0, std::abs(saved));
      *value = saved + h;
      const double plus = energy->Evaluate(groups, nullptr);
      *value = saved - h;
      const double minus = energy->Evaluate(groups, nullptr);
      *value = saved;
      const double fd = (plus - minus) / (2 * h);
      // Relative agreement, plus the rounding error of the differenced costs.
      EXPECT_NEAR(gradient[i], fd, 1e-4 * std::max(1.0, std::abs(fd)) + 1e-14 * cost / h)
          << "entry " << i;
      nonzero += gradient[i] != 0.0;
    }
    EXPECT_GE(nonzero, 3) << "the checked entries should include some that matter";
    return static_cast<int>(entries.size());
  }

  // Gradient entries over kDeformationGroups of the nodes of some boundary vertices of camera 0
  // and of some landmarks' nodes, so that every deformation term is exercised.
  std::vector<int> DeformationEntries(FrameEnergy* energy, int offset) const {
    energy->Evaluate(0, nullptr);  // the boundary sets at this point
    std::vector<int> entries;
    const std::vector<int>& boundary = energy->state().boundary(0);
    const int nodes = graph()->NumNodes();
    for (size_t b = 0; b < boundary.size() && entries.size() < 12; b += boundary.size() / 6 + 1) {
      const int k = graph()->vertex_node[graph()->vertex_begin[boundary[b]]];
      entries.push_back(offset + 3 * k + b % 3);
      entries.push_back(offset + 3 * nodes + 3 * k + b % 3);
    }
    for (int m = 0; m < 4; ++m)
      entries.push_back(offset + 3 * nodes + 3 * graph()->landmark_node[m] + m % 3);
    return entries;
  }

  const testing::DdcFrameScene* scene_ = nullptr;
};

TEST_F(FrameEnergyTest, MvblPoseStageGradientMatchesCentralDifferences) {
  std::mt19937 rng(1);
  Eigen::Vector3d t;
  const FrameObservations observations = Sample(&rng, -1, 2.0, &t);
  std::vector<std::unique_ptr<EnergyTerm>> terms = MakeTerms(kPoseTerms, LossWeights(), {});
  auto prior = std::make_unique<PosePriorTerm>(100.0);
  prior->SetTarget(scene_->pose);
  terms.push_back(std::move(prior));
  FrameEnergy energy(character(), nullptr, rig(), observations, std::move(terms));
  Perturb(&rng, t, &energy);
  const int dofs = character().skeleton.NumDofs();
  ExpectGradientMatches(&energy, kPoseGroups, {0, 3, 7, dofs, dofs + 1, dofs + 2}, 30, &rng);
}

TEST_F(FrameEnergyTest, MvblDeformationStageGradientMatchesCentralDifferences) {
  std::mt19937 rng(2);
  Eigen::Vector3d t;
  const FrameObservations observations = Sample(&rng, -1, 3.0, &t);
  LossWeights weights;
  weights.arap = 0.1;
  LossLayout layout;
  layout.silhouette_rows = 4;
  FrameEnergy energy(character(), graph(), rig(), observations, weights, kDeformationTerms, layout);
  Perturb(&rng, t, &energy);
  ExpectGradientMatches(&energy, kDeformationGroups, DeformationEntries(&energy, 0), 10, &rng);
}

TEST_F(FrameEnergyTest, JointRefinementGradientMatchesCentralDifferences) {
  std::mt19937 rng(3);
  Eigen::Vector3d t;
  const FrameObservations observations = Sample(&rng, -1, 3.0, &t);
  const std::unique_ptr<FrameEnergy> energy = JointEnergy(observations);
  Perturb(&rng, t, energy.get());
  const int dofs = character().skeleton.NumDofs();
  std::vector<int> entries = DeformationEntries(energy.get(), dofs + 3);
  for (int i : {0, 4, 9, dofs, dofs + 1, dofs + 2}) entries.push_back(i);
  ExpectGradientMatches(energy.get(), kAllGroups, entries, 20, &rng);
}

// MVBL's hand stage: L_sil of a subset of the vertices, coupled to the pose, with pose
// derivatives for some DOFs only (the others' gradient entries are 0 by design).
TEST_F(FrameEnergyTest, SilhouettePoseGradientOfSomeDofsMatchesCentralDifferences) {
  std::mt19937 rng(6);
  Eigen::Vector3d t;
  const FrameObservations observations = Sample(&rng, -1, 3.0, &t);
  SilhouetteTermOptions silhouette;
  silhouette.couple_pose = true;
  silhouette.rows = 4;
  for (int v = 0; v < character().mesh.NumVertices(); v += 2) silhouette.vertices.push_back(v);
  std::vector<std::unique_ptr<EnergyTerm>> terms;
  terms.push_back(std::make_unique<SilhouetteTerm>(silhouette));
  FrameEnergy energy(character(), graph(), rig(), observations, std::move(terms),
                     StateOptions(LossLayout()));
  EXPECT_EQ(energy.NumResidualBlocks(), static_cast<int>(silhouette.vertices.size()));
  std::vector<int> derivative, other;
  for (int d = 0; d < character().skeleton.NumDofs(); ++d)
    (character().skeleton.dofs[d].has_limits && d % 3 == 0 ? derivative : other).push_back(d);
  energy.state().SetDerivativeDofs(derivative);
  Perturb(&rng, t, &energy);
  ExpectGradientMatches(&energy, kDofsGroup, derivative, 0, &rng);
  Eigen::VectorXd gradient;
  energy.Evaluate(kDofsGroup, &gradient);
  for (int d : other) EXPECT_EQ(gradient[d], 0.0) << "dof " << d;
}

TEST_F(FrameEnergyTest, PoseTrainingGradientMatchesCentralDifferences) {
  std::mt19937 rng(4);
  const FrameObservations observations = Sample(&rng, 5, 2.0);
  LossLayout layout;
  layout.keypoint_translation = KeypointTranslation::kGlobalAlignment;
  FrameEnergy energy(character(), nullptr, rig(), observations, LossWeights(), kPoseTerms, layout);
  Perturb(&rng, Eigen::Vector3d::Zero(), &energy);
  ExpectGradientMatches(&energy, kDofsGroup, {0, 3, 7}, 40, &rng);
  // t is the closed form of the alignment, not a parameter: the translation gradient is zero.
  Eigen::VectorXd gradient;
  energy.Evaluate(kPoseGroups, &gradient);
  EXPECT_EQ(gradient.tail<3>().norm(), 0.0);
}

TEST_F(FrameEnergyTest, DeformationTrainingGradientMatchesCentralDifferences) {
  std::mt19937 rng(5);
  Eigen::Vector3d t;
  const FrameObservations observations = Sample(&rng, 9, 3.0, &t);
  FrameEnergy energy(character(), graph(), rig(), observations, LossWeights(), kDeformationTerms);
  Perturb(&rng, t, &energy);
  energy.parameters().dofs() = scene_->pose;  // the given pose and translation
  energy.parameters().translation() = t;
  ExpectGradientMatches(&energy, kDeformationGroups, DeformationEntries(&energy, 0), 10, &rng);
}

TEST_F(FrameEnergyTest, CostPerTermSumsToEvaluateAndToTheSolvedProblem) {
  std::mt19937 rng(6);
  Eigen::Vector3d t;
  const FrameObservations observations = Sample(&rng, -1, 3.0, &t);
  const std::unique_ptr<FrameEnergy> joint = JointEnergy(observations);
  FrameEnergy& energy = *joint;
  Perturb(&rng, t, &energy);
  const std::map<std::string, double> costs = energy.CostPerTerm();
  ASSERT_EQ(costs.size(), 6u);
  double sum = 0;
  for (const auto& [name, cost] : costs) {
    EXPECT_GT(cost, 0.0) << name;
    sum += cost;
  }
  const double total = energy.Evaluate(kAllGroups, nullptr);
  EXPECT_NEAR(sum, total, 1e-12 * total);
  double solved = 0;
  ASSERT_TRUE(energy.problem().Evaluate(ceres::Problem::EvaluateOptions(), &solved, nullptr,
                                        nullptr, nullptr));
  EXPECT_NEAR(solved, total, 1e-9 * total);
}

// L_kp by hand: 1/2 w sum_c,m lambda_m sigma_cm ||pi_c(W FK_m + t) - p_cm||^2.
double KeypointCostByHand(const Character& character, const Rig& rig,
                          const FrameObservations& observations, const Eigen::VectorXd& dofs,
                          const Eigen::Vector3d& t, double weight,
                          const std::vector<double>& lambda) {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(character.skeleton, dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d> landmarks;
  LandmarkPositions(character.skeleton, character.landmarks, world_from_joint, &landmarks);
  double cost = 0;
  for (int c = 0; c < rig.Size(); ++c) {
    for (size_t m = 0; m < landmarks.size(); ++m) {
      const Eigen::Vector3d& p = observations.keypoints[c][m];
      const Eigen::Vector3d x = observations.world_from_model * landmarks[m] + t;
      cost += 0.5 * weight * lambda[m] * EffectiveConfidence(p[2]) *
              (rig.cameras[c].Project(x) - p.head<2>()).squaredNorm();
    }
  }
  return cost;
}

TEST_F(FrameEnergyTest, LandmarkWeightsAndNewObservationsChangeTheCostAsByHand) {
  std::mt19937 rng(7);
  Eigen::Vector3d t_a, t_b;
  const FrameObservations a = Sample(&rng, 2, 2.0, &t_a);
  const FrameObservations b = Sample(&rng, 11, 4.0, &t_b);
  LossWeights weights;
  weights.keypoint = 2.0;
  FrameEnergy energy(character(), nullptr, rig(), a, weights, kKeypointTerm);
  Perturb(&rng, t_a, &energy);
  const Eigen::VectorXd dofs = energy.parameters().dofs();
  const int landmarks = character().landmarks.Size();
  std::vector<double> lambda(landmarks, 1.0);
  const double unweighted = KeypointCostByHand(character(), rig(), a, dofs, t_a, 2.0, lambda);
  energy.parameters().translation() = t_a;
  EXPECT_NEAR(energy.Evaluate(kPoseGroups, nullptr), unweighted, 1e-9 * unweighted);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  for (double& l : lambda) l = u(rng);
  lambda[0] = 0.0;
  energy.SetLandmarkWeights(lambda);
  const double weighted = KeypointCostByHand(character(), rig(), a, dofs, t_a, 2.0, lambda);
  EXPECT_NEAR(energy.Evaluate(kPoseGroups, nullptr), weighted, 1e-9 * weighted);
  EXPECT_GT(std::abs(weighted - unweighted), 1e-3 * unweighted);
  energy.SetObservations(b);  // other detections and another input camera
  energy.parameters().translation() = t_b;
  const double other = KeypointCostByHand(character(), rig(), b, dofs, t_b, 2.0, lambda);
  EXPECT_NEAR(energy.Evaluate(kPoseGroups, nullptr), other, 1e-9 * other);
  EXPECT_THROW(energy.SetLandmarkWeights({1.0}), Error);
}

TEST_F(FrameEnergyTest, RetargetedEnergyEqualsAFreshOneInBothTrainingModes) {
  std::mt19937 rng(8);
  Eigen::Vector3d t_a, t_b;
  const FrameObservations a = Sample(&rng, 1, 2.0, &t_a);
  const FrameObservations b = Sample(&rng, 6, 5.0, &t_b);
  LossLayout pose_layout;
  pose_layout.keypoint_translation = KeypointTranslation::kGlobalAlignment;
  const struct {
    unsigned terms, groups;
    LossLayout layout;
  } modes[] = {{kPoseTerms, kDofsGroup, pose_layout}, {kDeformationTerms, kDeformationGroups, {}}};
  for (const auto& mode : modes) {
    FrameEnergy reused(character(), graph(), rig(), a, LossWeights(), mode.terms, mode.layout);
    FrameEnergy fresh(character(), graph(), rig(), b, LossWeights(), mode.terms, mode.layout);
    std::mt19937 same(9);
    Perturb(&same, t_b, &reused);
    same.seed(9);
    Perturb(&same, t_b, &fresh);
    Eigen::VectorXd g_reused, g_fresh;
    const double before = reused.Evaluate(mode.groups, &g_reused);
    reused.SetObservations(b);
    const double after = reused.Evaluate(mode.groups, &g_reused);
    EXPECT_NE(before, after);
    EXPECT_EQ(after, fresh.Evaluate(mode.groups, &g_fresh));
    EXPECT_EQ((g_reused - g_fresh).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST_F(FrameEnergyTest, EvaluateAndRetargetDoNotAllocateOnceWarm) {
  if (!DEEPCAP_COUNTS_ALLOCATIONS) GTEST_SKIP() << "the allocation counter needs glibc and no sanitizer";
  std::mt19937 rng(10);
  Eigen::Vector3d t_a, t_b;
  const FrameObservations a = Sample(&rng, 0, 2.0, &t_a);
  const FrameObservations b = Sample(&rng, 7, 4.0, &t_b);
  LossLayout pose_layout;
  pose_layout.keypoint_translation = KeypointTranslation::kGlobalAlignment;
  FrameEnergy pose(character(), nullptr, rig(), a, LossWeights(), kPoseTerms, pose_layout);
  FrameEnergy deformation(character(), graph(), rig(), a, LossWeights(), kDeformationTerms);
  Perturb(&rng, t_a, &pose);
  Perturb(&rng, t_a, &deformation);
  Eigen::VectorXd gradient;
  for (const auto& [energy, groups] : {std::pair{&pose, unsigned{kDofsGroup}},
                                       std::pair{&deformation, unsigned{kDeformationGroups}}}) {
    for (int warm = 0; warm < 2; ++warm) {
      energy->SetObservations(warm ? a : b);
      energy->Evaluate(groups, &gradient);
    }
    testing::allocations = 0;
    testing::count_allocations = true;
    for (const FrameObservations* o : {&b, &a}) {
      energy->SetObservations(*o);
      double cost;
      const bool ok = energy->TryEvaluate(groups, &cost, &gradient, nullptr);
      EXPECT_TRUE(ok);
    }
    testing::count_allocations = false;
    EXPECT_EQ(testing::allocations.load(), 0) << "groups " << groups;
  }
}

TEST_F(FrameEnergyTest, FailureNamesTheFrameAndTheTerm) {
  std::mt19937 rng(11);
  Eigen::Vector3d t;
  FrameObservations observations = Sample(&rng, -1, 0.0, &t);
  observations.frame = 812;
  FrameEnergy energy(character(), nullptr, rig(), observations, LossWeights(), kPoseTerms);
  energy.parameters().dofs() = scene_->pose;
  // Move the body from the ring's centre (4 m in front of camera 0) to 1 m behind the camera.
  const Eigen::Vector3d forward = rig().cameras[0].cam_from_world.rotation.row(2).transpose();
  energy.parameters().translation() = t - 5000.0 * forward;
  double cost = -1;
  std::string error;
  Eigen::VectorXd gradient;
  EXPECT_FALSE(energy.TryEvaluate(kPoseGroups, &cost, &gradient, &error));
  EXPECT_NE(error.find("frame 812"), std::string::npos) << error;
  EXPECT_NE(error.find("keypoint term"), std::string::npos) << error;
  EXPECT_NE(error.find("behind a camera"), std::string::npos) << error;
  EXPECT_THROW(energy.Evaluate(kPoseGroups, nullptr), Error);
}

TEST_F(FrameEnergyTest, AToyTermRegistersWithoutTouchingTheEnergy) {
  std::mt19937 rng(12);
  Eigen::Vector3d t;
  const FrameObservations observations = Sample(&rng, -1, 2.0, &t);
  const Eigen::Vector3d target = t + Eigen::Vector3d(10, -20, 30);
  std::vector<std::unique_ptr<EnergyTerm>> terms = MakeTerms(kPoseTerms, LossWeights(), {});
  terms.push_back(std::make_unique<ToyTerm>(0.5, target));
  FrameEnergy energy(character(), nullptr, rig(), observations, std::move(terms));
  Perturb(&rng, t, &energy);
  const Eigen::Vector3d at = energy.parameters().translation();
  const std::map<std::string, double> costs = energy.CostPerTerm();
  ASSERT_EQ(costs.count("toy"), 1u);
  EXPECT_NEAR(costs.at("toy"), 0.25 * (at - target).squaredNorm(), 1e-9);
  const int dofs = character().skeleton.NumDofs();
  ExpectGradientMatches(&energy, kPoseGroups, {dofs, dofs + 1, dofs + 2}, 5, &rng);
  // Two terms with one name are refused.
  std::vector<std::unique_ptr<EnergyTerm>> twice;
  twice.push_back(std::make_unique<ToyTerm>(1.0, target));
  twice.push_back(std::make_unique<ToyTerm>(1.0, target));
  EXPECT_THROW(FrameEnergy(character(), nullptr, rig(), observations, std::move(twice)), Error);
}

TEST_F(FrameEnergyTest, PoolBatchEqualsSerialBitForBit) {
  std::mt19937 rng(13);
  std::vector<FrameObservations> observations;
  std::vector<Eigen::VectorXd> dofs;
  std::vector<Eigen::Vector3d> translations;
  std::normal_distribution<double> n;
  for (int s = 0; s < 6; ++s) {
    Eigen::Vector3d t;
    observations.push_back(Sample(&rng, (3 * s) % rig().Size(), 2.0 * s, &t));
    translations.push_back(t);
    dofs.push_back(scene_->pose);
    for (int d = 6; d < dofs.back().size(); ++d) dofs.back()[d] += 0.01 * n(rng);
  }
  std::vector<double> euler(3 * graph()->NumNodes());
  for (double& a : euler) a = 0.02 * n(rng);
  LossLayout pose_layout;
  pose_layout.keypoint_translation = KeypointTranslation::kGlobalAlignment;
  const struct {
    unsigned terms, groups;
    LossLayout layout;
  } modes[] = {{kPoseTerms, kDofsGroup, pose_layout}, {kDeformationTerms, kDeformationGroups, {}}};
  for (const auto& mode : modes) {
    auto factory = [&] {
      return std::make_unique<FrameEnergy>(character(), graph(), rig(), observations[0],
                                           LossWeights(), mode.terms, mode.layout);
    };
    std::vector<EnergySample> samples(observations.size());
    for (size_t s = 0; s < samples.size(); ++s) {
      samples[s].observations = &observations[s];
      samples[s].dofs = dofs[s].data();
      samples[s].translation = translations[s].data();
      if (s % 2) samples[s].node_euler = euler.data();
    }
    BatchEvaluation serial, parallel, again;
    EnergyPool one(factory, 1), two(factory, 2);
    one.Evaluate(samples, mode.groups, &serial);
    two.Evaluate(samples, mode.groups, &parallel);
    std::reverse(samples.begin(), samples.end());  // another order, other energies' history
    two.Evaluate(samples, mode.groups, &again);
    ASSERT_TRUE(serial.ok() && parallel.ok() && again.ok());
    EXPECT_GT(serial.costs.minCoeff(), 0.0);
    EXPECT_EQ((serial.costs - parallel.costs).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((serial.gradients - parallel.gradients).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((serial.term_costs - parallel.term_costs).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((serial.costs.reverse() - again.costs).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((serial.gradients.colwise().reverse() - again.gradients).cwiseAbs().maxCoeff(), 0.0);
    // A single energy evaluating the same sample gives the pool's numbers.
    FrameEnergy single(character(), graph(), rig(), observations[3], LossWeights(), mode.terms,
                       mode.layout);
    single.parameters().dofs() = dofs[3];
    single.parameters().translation() = translations[3];
    single.parameters().SetDeformation(euler, {});
    Eigen::VectorXd gradient;
    EXPECT_EQ(single.Evaluate(mode.groups, &gradient), serial.costs[3]);
    EXPECT_EQ((gradient.transpose() - serial.gradients.row(3)).cwiseAbs().maxCoeff(), 0.0);
  }
}

}  // namespace
}  // namespace deepcap
