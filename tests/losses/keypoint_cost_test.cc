#include "losses/keypoint_cost.h"

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <atomic>
#include <iomanip>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "io/character_io.h"
#include "losses/allocation_counter.h"
#include "losses/keypoint_scene.h"
#include "test_data.h"

namespace deepcap {
namespace {

using testing::allocations;
using testing::count_allocations;
using testing::Detect;
using testing::PosedLandmarks;
using testing::RandomPose;

const std::vector<const ceres::Manifold*>* kNoManifolds = nullptr;

std::string Scientific(double value) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << value;
  return out.str();
}

// The DDC character and a 14-camera ring around its rest pose, loaded once.
class KeypointCostTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(testing::DdcPath("ddc.character"))) return;
    character_ = std::make_unique<Character>(LoadCharacter(testing::DdcPath("ddc.character")));
    const Eigen::Vector3d centre =
        testing::Centroid(PosedLandmarks(*character_, character_->rest_dofs));
    rig_ = std::make_unique<Rig>(testing::MakeRingRig(centre));
  }
  void SetUp() override {
    if (!character_) GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  }

  // Detect (keypoint_scene.h) of the character's landmarks at `dofs` in the ring.
  FrameObservations DetectPose(const Eigen::VectorXd& dofs, double noise_px, double low_fraction,
                               std::mt19937* rng) const {
    return Detect(*rig_, PosedLandmarks(*character_, dofs), noise_px, low_fraction, rng);
  }

  std::unique_ptr<KeypointCost> MakeCost(const FrameObservations& observations,
                                         KeypointTranslation mode,
                                         const RigidTransformd& world_from_model = {}) const {
    KeypointCostOptions options;
    options.translation = mode;
    options.world_from_model = world_from_model;
    return std::make_unique<KeypointCost>(character_->skeleton, character_->landmarks, *rig_,
                                          observations, options);
  }

  // Residuals (and optionally Jacobians) at dofs (and t).
  static bool Evaluate(const KeypointCost& cost, const Eigen::VectorXd& dofs,
                       const Eigen::Vector3d& t, Eigen::VectorXd* residuals,
                       std::vector<Eigen::MatrixXd>* jacobians = nullptr) {
    const double* parameters[2] = {dofs.data(), t.data()};
    residuals->resize(cost.num_residuals());
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    std::vector<RowMajor> storage;
    std::vector<double*> pointers;
    if (jacobians != nullptr) {
      for (int size : cost.parameter_block_sizes()) {
        storage.emplace_back(cost.num_residuals(), size);
        storage.back().setConstant(12345.0);  // everything must be overwritten
      }
      for (RowMajor& j : storage) pointers.push_back(j.data());
    }
    const bool ok = cost.Evaluate(parameters, residuals->data(),
                                  jacobians != nullptr ? pointers.data() : nullptr);
    if (jacobians != nullptr) jacobians->assign(storage.begin(), storage.end());
    return ok;
  }

  static std::unique_ptr<Character> character_;
  static std::unique_ptr<Rig> rig_;
};

std::unique_ptr<Character> KeypointCostTest::character_;
std::unique_ptr<Rig> KeypointCostTest::rig_;

// A rotation about the character's centre, as a PoseNet's R_c'^T would turn it.
RigidTransformd RotationAbout(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis_angle) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()).toRotationMatrix();
  return RigidTransformd(r, centre - r * centre);
}

TEST_F(KeypointCostTest, AnalyticJacobiansPassTheGradientCheckerInBothModes) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Eigen::Vector3d centre =
      testing::Centroid(PosedLandmarks(*character_, character_->rest_dofs));
  double worst[2] = {0.0, 0.0};
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd truth = RandomPose(*character_, 0.3, &rng);
    const FrameObservations observations = DetectPose(truth, 2.0, 0.2, &rng);
    Eigen::VectorXd dofs = truth;
    for (int d = 0; d < dofs.size(); ++d) dofs[d] += 0.1 * uniform(rng);
    const Eigen::Vector3d t(50 * uniform(rng), 50 * uniform(rng), 50 * uniform(rng));
    // Every other trial with a fixed world_from_model rotation.
    const RigidTransformd world_from_model =
        trial % 2 == 0 ? RigidTransformd()
                       : RotationAbout(centre, 0.4 * Eigen::Vector3d(uniform(rng), uniform(rng),
                                                                     uniform(rng)));
    for (int mode = 0; mode < 2; ++mode) {
      const auto cost = MakeCost(observations,
                                 mode == 0 ? KeypointTranslation::kTranslationBlock
                                           : KeypointTranslation::kGlobalAlignment,
                                 world_from_model);
      ceres::NumericDiffOptions numeric_options;
      ceres::GradientChecker checker(cost.get(), kNoManifolds, numeric_options);
      ceres::GradientChecker::ProbeResults results;
      const double* parameters[2] = {dofs.data(), t.data()};
      EXPECT_TRUE(checker.Probe(parameters, 1e-4, &results))
          << "trial " << trial << " mode " << mode << "\n"
          << results.error_log.substr(0, 2000);
      EXPECT_LE(results.maximum_relative_error, 1e-4);
      worst[mode] = std::max(worst[mode], results.maximum_relative_error);
    }
  }
  RecordProperty("max_relative_error_translation_block", Scientific(worst[0]));
  RecordProperty("max_relative_error_global_alignment", Scientific(worst[1]));
}

TEST_F(KeypointCostTest, ZeroAtTheTruthWithNoiseFreeDetections) {
  std::mt19937 rng(3);
  const Eigen::VectorXd truth = RandomPose(*character_, 0.3, &rng);
  const FrameObservations observations = DetectPose(truth, 0.0, 0.2, &rng);
  for (KeypointTranslation mode :
       {KeypointTranslation::kTranslationBlock, KeypointTranslation::kGlobalAlignment}) {
    const auto cost = MakeCost(observations, mode);
    Eigen::VectorXd residuals;
    ASSERT_TRUE(Evaluate(*cost, truth, Eigen::Vector3d::Zero(), &residuals));
    EXPECT_LT(residuals.cwiseAbs().maxCoeff(), 1e-7);
    // And not zero away from it.
    Eigen::VectorXd moved = truth;
    moved[character_->skeleton.FindDof("rotate_y")] += 0.05;
    ASSERT_TRUE(Evaluate(*cost, moved, Eigen::Vector3d::Zero(), &residuals));
    EXPECT_GT(residuals.squaredNorm(), 1.0);
  }
}

TEST_F(KeypointCostTest, GlobalAlignmentCancelsTheRootTranslation) {
  std::mt19937 rng(5);
  const Eigen::VectorXd truth = RandomPose(*character_, 0.3, &rng);
  const FrameObservations observations = DetectPose(truth, 1.0, 0.1, &rng);
  const auto cost = MakeCost(observations, KeypointTranslation::kGlobalAlignment);
  Eigen::VectorXd moved = truth;
  const int tx = character_->skeleton.FindDof("translate_x");
  moved[tx] += 0.3;  // 300 mm
  Eigen::VectorXd r0, r1;
  std::vector<Eigen::MatrixXd> jacobians;
  ASSERT_TRUE(Evaluate(*cost, truth, Eigen::Vector3d::Zero(), &r0, &jacobians));
  ASSERT_TRUE(Evaluate(*cost, moved, Eigen::Vector3d::Zero(), &r1));
  EXPECT_LT((r0 - r1).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_TRUE(jacobians[0].col(tx).isZero(0.0));
  ASSERT_EQ(jacobians.size(), 1u);  // no translation block in this mode
  // With noisy detections the landmarks land near the truth: t is the true root translation.
  std::vector<Eigen::Vector3d> landmarks;
  const double* parameters[1] = {moved.data()};
  cost->LandmarksInWorld(parameters, &landmarks);
  const std::vector<Eigen::Vector3d> expected = PosedLandmarks(*character_, truth);
  for (size_t m = 0; m < landmarks.size(); ++m) EXPECT_LT((landmarks[m] - expected[m]).norm(), 5.0);
}

TEST_F(KeypointCostTest, LowConfidenceAndBrokenDetectionsGiveZeroResidualsAndRows) {
  std::mt19937 rng(11);
  const Eigen::VectorXd truth = RandomPose(*character_, 0.3, &rng);
  FrameObservations observations = DetectPose(truth, 3.0, 0.3, &rng);
  observations.keypoints[2][5] = Eigen::Vector3d(-500, 4000, 0.399);  // wild but unconfident
  const double nan = std::numeric_limits<double>::quiet_NaN();
  observations.keypoints[3][6] = Eigen::Vector3d(nan, nan, 0.9);  // broken: counts as missing
  int low = 0;
  for (KeypointTranslation mode :
       {KeypointTranslation::kTranslationBlock, KeypointTranslation::kGlobalAlignment}) {
    const auto cost = MakeCost(observations, mode);
    Eigen::VectorXd residuals;
    std::vector<Eigen::MatrixXd> jacobians;
    Eigen::VectorXd dofs = truth;
    dofs.array() += 0.05;
    ASSERT_TRUE(Evaluate(*cost, dofs, Eigen::Vector3d(10, 20, 30), &residuals, &jacobians));
    low = 0;
    const int num_landmarks = cost->NumLandmarks();
    for (int c = 0; c < cost->NumCameras(); ++c) {
      for (int m = 0; m < num_landmarks; ++m) {
        const int i = c * num_landmarks + m;
        const bool unconfident =
            observations.keypoints[c][m][2] < 0.4 || !observations.keypoints[c][m].allFinite();
        for (int k = 0; k < 2; ++k) {
          if (unconfident) {
            EXPECT_EQ(residuals[2 * i + k], 0.0);
            for (const Eigen::MatrixXd& j : jacobians) EXPECT_TRUE(j.row(2 * i + k).isZero(0.0));
          } else {
            EXPECT_NE(residuals[2 * i + k], 0.0);
          }
        }
        low += unconfident;
      }
    }
  }
  EXPECT_GT(low, 30);  // about 30% of the 294 detections
}

TEST_F(KeypointCostTest, LandmarkWeightsScaleTheCost) {
  std::mt19937 rng(17);
  const Eigen::VectorXd truth = RandomPose(*character_, 0.3, &rng);
  const FrameObservations observations = DetectPose(truth, 3.0, 0.1, &rng);
  for (KeypointTranslation mode :
       {KeypointTranslation::kTranslationBlock, KeypointTranslation::kGlobalAlignment}) {
    const auto cost = MakeCost(observations, mode);
    const int num_landmarks = cost->NumLandmarks();
    // Per landmark, its share of the cost at lambda = 1.
    Eigen::VectorXd r;
    ASSERT_TRUE(Evaluate(*cost, truth, Eigen::Vector3d::Zero(), &r));
    std::vector<double> share(num_landmarks, 0.0);
    for (int i = 0; i < r.size(); ++i) share[(i / 2) % num_landmarks] += r[i] * r[i];
    std::vector<double> lambda(num_landmarks);
    double expected = 0.0;
    for (int m = 0; m < num_landmarks; ++m) {
      lambda[m] = 0.25 * (m % 5);
      expected += lambda[m] * share[m];
    }
    cost->SetLandmarkWeights(lambda);
    ASSERT_TRUE(Evaluate(*cost, truth, Eigen::Vector3d::Zero(), &r));
    EXPECT_NEAR(r.squaredNorm(), expected, 1e-9 * expected);
    EXPECT_GT(expected, 0.0);
    // The global translation does not depend on lambda.
    EXPECT_THROW(cost->SetLandmarkWeights({1.0, 2.0}), Error);
  }
}

TEST_F(KeypointCostTest, NewDetectionsActAsANewCost) {
  std::mt19937 rng(18);
  const Eigen::VectorXd first = RandomPose(*character_, 0.3, &rng);
  const Eigen::VectorXd second = RandomPose(*character_, 0.3, &rng);
  const FrameObservations a = DetectPose(first, 3.0, 0.1, &rng);
  const FrameObservations b = DetectPose(second, 3.0, 0.1, &rng);
  // Both modes: with the global alignment the re-targeted cost recomputes the alignment too.
  for (const KeypointTranslation mode :
       {KeypointTranslation::kTranslationBlock, KeypointTranslation::kGlobalAlignment}) {
    const auto reused = MakeCost(a, mode);
    reused->SetDetections(b.keypoints);
    const auto fresh = MakeCost(b, mode);
    Eigen::VectorXd r_reused, r_fresh;
    std::vector<Eigen::MatrixXd> j_reused, j_fresh;
    ASSERT_TRUE(Evaluate(*reused, second, Eigen::Vector3d::Zero(), &r_reused, &j_reused));
    ASSERT_TRUE(Evaluate(*fresh, second, Eigen::Vector3d::Zero(), &r_fresh, &j_fresh));
    EXPECT_GT(r_fresh.norm(), 0.0);
    EXPECT_EQ((r_reused - r_fresh).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((j_reused[0] - j_fresh[0]).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_THROW(reused->SetDetections({}), Error);
  }
}

TEST_F(KeypointCostTest, WeightScalesResidualsBySquareRoot) {
  std::mt19937 rng(19);
  const Eigen::VectorXd truth = RandomPose(*character_, 0.3, &rng);
  const FrameObservations observations = DetectPose(truth, 3.0, 0.1, &rng);
  KeypointCostOptions options;
  const KeypointCost unit(character_->skeleton, character_->landmarks, *rig_, observations,
                          options);
  options.weight = 9.0;
  const KeypointCost weighted(character_->skeleton, character_->landmarks, *rig_, observations,
                              options);
  Eigen::VectorXd r1, r9;
  ASSERT_TRUE(Evaluate(unit, truth, Eigen::Vector3d::Zero(), &r1));
  ASSERT_TRUE(Evaluate(weighted, truth, Eigen::Vector3d::Zero(), &r9));
  EXPECT_LT((r9 - 3.0 * r1).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(KeypointCostTest, MvblSolveRecoversThePose) {
  std::mt19937 rng(23);
  const Eigen::VectorXd truth = RandomPose(*character_, 0.2, &rng);
  const FrameObservations observations = DetectPose(truth, 0.0, 0.0, &rng);
  const auto cost = MakeCost(observations, KeypointTranslation::kTranslationBlock);
  Eigen::VectorXd dofs = truth;
  for (int d = 0; d < dofs.size(); ++d)
    dofs[d] += 0.05 * std::uniform_real_distribution<>(-1, 1)(rng);
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(cost.get(), nullptr, dofs.data(), t.data());
  problem.SetParameterBlockConstant(t.data());
  ceres::Solver::Options options;
  options.max_num_iterations = 100;
  options.num_threads = 2;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  EXPECT_LT(summary.final_cost, 1e-6) << summary.BriefReport();
  std::vector<Eigen::Vector3d> landmarks;
  const double* parameters[2] = {dofs.data(), t.data()};
  cost->LandmarksInWorld(parameters, &landmarks);
  const std::vector<Eigen::Vector3d> expected = PosedLandmarks(*character_, truth);
  for (size_t m = 0; m < landmarks.size(); ++m) EXPECT_LT((landmarks[m] - expected[m]).norm(), 0.1);
}

TEST_F(KeypointCostTest, EvaluateDoesNotAllocateOnceWarm) {
#if !DEEPCAP_COUNTS_ALLOCATIONS
  GTEST_SKIP() << "allocation counting needs glibc and no sanitizer";
#else
  std::mt19937 rng(37);
  const Eigen::VectorXd truth = RandomPose(*character_, 0.3, &rng);
  const FrameObservations observations = DetectPose(truth, 2.0, 0.2, &rng);
  for (KeypointTranslation mode :
       {KeypointTranslation::kTranslationBlock, KeypointTranslation::kGlobalAlignment}) {
    const auto cost = MakeCost(observations, mode);
    const Eigen::Vector3d t(1, 2, 3);
    const double* parameters[2] = {truth.data(), t.data()};
    std::vector<double> residuals(cost->num_residuals());
    std::vector<double> jacobian_dofs(cost->num_residuals() * truth.size());
    std::vector<double> jacobian_t(cost->num_residuals() * 3);
    double* jacobians[2] = {jacobian_dofs.data(), jacobian_t.data()};
    // A thread's first evaluation sizes its scratch: the counter sees that.
    allocations = 0;
    std::thread([&] {
      count_allocations = true;
      EXPECT_TRUE(cost->Evaluate(parameters, residuals.data(), jacobians));
      count_allocations = false;
    }).join();
    EXPECT_GT(allocations.load(), 0);
    ASSERT_TRUE(cost->Evaluate(parameters, residuals.data(), jacobians));  // warms this thread
    allocations = 0;
    count_allocations = true;
    const bool ok = cost->Evaluate(parameters, residuals.data(), jacobians) &&
                    cost->Evaluate(parameters, residuals.data(), nullptr);
    count_allocations = false;
    EXPECT_TRUE(ok);
    EXPECT_EQ(allocations.load(), 0);
  }
#endif
}

TEST_F(KeypointCostTest, ConcurrentEvaluationsAgree) {
  std::mt19937 rng(41);
  const Eigen::VectorXd truth = RandomPose(*character_, 0.3, &rng);
  const FrameObservations observations = DetectPose(truth, 2.0, 0.2, &rng);
  const auto cost = MakeCost(observations, KeypointTranslation::kGlobalAlignment);
  std::vector<Eigen::VectorXd> poses;
  for (int k = 0; k < 4; ++k) poses.push_back(RandomPose(*character_, 0.3, &rng));
  // Sequential reference values and Jacobians.
  std::vector<Eigen::VectorXd> expected(poses.size());
  std::vector<std::vector<Eigen::MatrixXd>> expected_jacobians(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    ASSERT_TRUE(
        Evaluate(*cost, poses[k], Eigen::Vector3d::Zero(), &expected[k], &expected_jacobians[k]));
  }
  std::vector<std::thread> threads;
  std::atomic<int> mismatches{0};
  for (size_t k = 0; k < poses.size(); ++k) {
    threads.emplace_back([&, k] {
      for (int repeat = 0; repeat < 20; ++repeat) {
        Eigen::VectorXd r;
        std::vector<Eigen::MatrixXd> j;
        if (!Evaluate(*cost, poses[k], Eigen::Vector3d::Zero(), &r, &j) || r != expected[k] ||
            j[0] != expected_jacobians[k][0]) {
          ++mismatches;
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST_F(KeypointCostTest, LandmarkBehindACameraFailsTheEvaluation) {
  std::mt19937 rng(29);
  const Eigen::VectorXd truth = RandomPose(*character_, 0.3, &rng);
  const FrameObservations observations = DetectPose(truth, 0.0, 0.0, &rng);
  const auto cost = MakeCost(observations, KeypointTranslation::kTranslationBlock);
  const Eigen::Vector3d far = rig_->cameras[0].CenterInWorld() * 3.0;
  Eigen::VectorXd residuals;
  EXPECT_FALSE(Evaluate(*cost, truth, far, &residuals));
}

TEST_F(KeypointCostTest, RejectsObservationsOfTheWrongShape) {
  std::mt19937 rng(31);
  FrameObservations observations = DetectPose(character_->rest_dofs, 0.0, 0.0, &rng);
  observations.keypoints[4].pop_back();
  try {
    MakeCost(observations, KeypointTranslation::kTranslationBlock);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("camera cam4: expected 21 keypoints, found 20"),
              std::string::npos)
        << e.what();
  }
  observations.keypoints.pop_back();
  EXPECT_THROW(MakeCost(observations, KeypointTranslation::kGlobalAlignment), Error);
}

}  // namespace
}  // namespace deepcap
