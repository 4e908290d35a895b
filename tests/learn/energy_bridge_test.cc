// The Ceres -> LibTorch bridge on the DDC actor: PoseNet's training loss (L_kp with the global
// alignment and world_from_model = R_c'^T of each sample's input camera, plus L_limit).
#include "learn/energy_bridge.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <random>

#include "core/error.h"
#include "learn/posenet.h"
#include "losses/ddc_frame_scene.h"
#include "losses/keypoint_scene.h"

namespace deepcap {
namespace {

class EnergyBridgeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = testing::DdcFrameScene::Get();
    if (!scene_) GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
    const Character& character = *scene_->character;
    const Rig& rig = *scene_->rig;
    indices_ = RegressedDofs(character.skeleton);
    std::mt19937 rng(1);
    const std::vector<Eigen::Vector3d> landmarks = testing::PosedLandmarks(character, scene_->pose);
    const Eigen::Vector3d centre = testing::Centroid(landmarks);
    for (int camera : {0, 5, 9}) {  // one sample per input camera
      const RigidTransformd world_from_model = ModelFrameOfCamera(rig.cameras[camera]);
      std::vector<Eigen::Vector3d> seen;
      for (const Eigen::Vector3d& l : landmarks) seen.push_back(world_from_model * l);
      const Eigen::Vector3d t = centre - testing::Centroid(seen);
      for (Eigen::Vector3d& p : seen) p += t;
      FrameObservations o = testing::Detect(rig, seen, 2.0, 0.1, &rng);
      o.world_from_model = world_from_model;
      o.input_camera = camera;
      observations_.push_back(std::move(o));
    }
    LossLayout layout;
    layout.keypoint_translation = KeypointTranslation::kGlobalAlignment;
    layout_ = layout;
    pool_ = std::make_unique<EnergyPool>(
        [&] {
          return std::make_unique<FrameEnergy>(character, nullptr, rig, observations_[0],
                                               LossWeights(), kPoseTerms, layout_);
        },
        2);
    for (const FrameObservations& o : observations_) {
      EnergySample sample;
      sample.observations = &o;
      samples_.push_back(sample);
    }
    bridge_.groups = kDofsGroup;
    bridge_.indices = indices_;
  }

  // Outputs near the true pose: [samples, regressed DOFs], double.
  torch::Tensor Outputs(double noise, int seed) const {
    torch::manual_seed(seed);
    std::vector<double> truth;
    for (int d : indices_) truth.push_back(scene_->pose[d]);
    const torch::Tensor row = torch::tensor(truth, torch::kDouble);
    return row.repeat({static_cast<int64_t>(samples_.size()), 1}) +
           noise *
               torch::randn({static_cast<int64_t>(samples_.size()), row.size(0)}, torch::kDouble);
  }

  double Loss(const torch::Tensor& outputs) {
    torch::NoGradGuard no_grad;
    return EnergyLoss(outputs, samples_, bridge_, pool_.get()).item<double>();
  }

  const testing::DdcFrameScene* scene_ = nullptr;
  std::vector<int> indices_;
  std::vector<FrameObservations> observations_;
  LossLayout layout_;
  std::unique_ptr<EnergyPool> pool_;
  std::vector<EnergySample> samples_;
  BridgeLayout bridge_;
};

TEST_F(EnergyBridgeTest, GradientMatchesCentralDifferencesThroughTheOutputs) {
  torch::Tensor outputs = Outputs(0.05, 3).requires_grad_(true);
  const torch::Tensor loss = EnergyLoss(outputs, samples_, bridge_, pool_.get());
  loss.backward();
  const torch::Tensor gradient = outputs.grad();
  ASSERT_TRUE(gradient.defined());
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> column(0, static_cast<int>(indices_.size()) - 1);
  int nonzero = 0;
  for (int probe = 0; probe < 24; ++probe) {
    const int s = probe % 3, j = probe < 6 ? probe : column(rng);
    const double h = 1e-5;
    torch::Tensor plus = outputs.detach().clone(), minus = outputs.detach().clone();
    plus[s][j] += h;
    minus[s][j] -= h;
    const double fd = (Loss(plus) - Loss(minus)) / (2 * h);
    const double g = gradient[s][j].item<double>();
    EXPECT_NEAR(g, fd, 1e-6 * std::max(std::abs(fd), 1.0))
        << "sample " << s << ", DOF " << indices_[j];
    nonzero += g != 0.0;
  }
  EXPECT_GE(nonzero, 6);
}

TEST_F(EnergyBridgeTest, LossIsTheMeanOfEachSamplesFrameEnergy) {
  const torch::Tensor outputs = Outputs(0.05, 5);
  BridgeResult result;
  const double loss = EnergyLoss(outputs, samples_, bridge_, pool_.get(), &result).item<double>();
  double sum = 0;
  for (size_t s = 0; s < samples_.size(); ++s) {
    FrameEnergy energy(*scene_->character, nullptr, *scene_->rig, observations_[s], LossWeights(),
                       kPoseTerms, layout_);
    for (size_t j = 0; j < indices_.size(); ++j)
      energy.parameters().dofs()[indices_[j]] = outputs[s][j].item<double>();
    const double cost = energy.Evaluate(kDofsGroup, nullptr);
    EXPECT_EQ(result.evaluation.costs[s], cost);
    sum += cost;
  }
  EXPECT_NEAR(loss, sum / samples_.size(), 1e-12 * sum);
  // A float network output gives the same loss to float precision.
  EXPECT_NEAR(EnergyLoss(outputs.to(torch::kFloat), samples_, bridge_, pool_.get()).item<double>(),
              loss, 1e-4 * loss);
  EXPECT_THROW(EnergyLoss(outputs.slice(1, 0, 3), samples_, bridge_, pool_.get()), Error);
}

TEST_F(EnergyBridgeTest, AFailedSampleEndsTheStepOrIsLeftOut) {
  // Sample 1 cannot be evaluated: its model frame is not a rotation.
  const torch::Tensor outputs = Outputs(0.02, 7);
  std::vector<FrameObservations> broken = observations_;
  broken[1].world_from_model.rotation(0, 0) = std::nan("");
  broken[1].frame = 17;
  std::vector<EnergySample> samples = samples_;
  samples[1].observations = &broken[1];
  BridgeResult result;
  {
    torch::NoGradGuard no_grad;
    EnergyLoss(outputs, samples_, bridge_, pool_.get(), &result);
  }
  const double kept = (result.evaluation.costs[0] + result.evaluation.costs[2]) / 2;
  try {
    EnergyLoss(outputs, samples, bridge_, pool_.get());
    ADD_FAILURE() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sample 1: frame 17"), std::string::npos) << e.what();
  }
  BridgeLayout skipping = bridge_;
  skipping.skip_failed_samples = true;
  torch::Tensor x = outputs.clone().requires_grad_(true);
  const torch::Tensor loss = EnergyLoss(x, samples, skipping, pool_.get(), &result);
  EXPECT_FALSE(result.evaluation.errors[1].empty());
  EXPECT_NEAR(loss.item<double>(), kept, 1e-9 * kept);
  loss.backward();
  EXPECT_EQ(x.grad()[1].abs().sum().item<double>(), 0.0);
  EXPECT_GT(x.grad()[0].abs().sum().item<double>(), 0.0);
  // None evaluates: an error all the same.
  for (EnergySample& sample : samples) sample.observations = &broken[1];
  EXPECT_THROW(EnergyLoss(outputs, samples, skipping, pool_.get()), Error);
}

TEST_F(EnergyBridgeTest, OneOptimiserStepOfPoseNetLowersTheLoss) {
  torch::manual_seed(6);
  std::vector<double> mean;
  for (int d : indices_) mean.push_back(scene_->pose[d] + 0.05);
  PoseNet net(ResNetDepth::k18, 4, mean);
  const torch::Tensor images = torch::randn({static_cast<int64_t>(samples_.size()), 3, 32, 32});
  torch::optim::SGD optimiser(net->parameters(), torch::optim::SGDOptions(1.0));
  torch::Tensor loss = EnergyLoss(net->forward(images), samples_, bridge_, pool_.get());
  loss.backward();
  double squared = 0;
  for (const torch::Tensor& p : net->parameters()) squared += p.grad().pow(2).sum().item<double>();
  ASSERT_GT(squared, 0.0);
  // A step predicted to lower the loss by 1%.
  const double before = loss.item<double>();
  static_cast<torch::optim::SGDOptions&>(optimiser.param_groups()[0].options())
      .lr(0.01 * before / squared);
  optimiser.step();
  const double after =
      EnergyLoss(net->forward(images), samples_, bridge_, pool_.get()).item<double>();
  EXPECT_LT(after, before);
}

}  // namespace
}  // namespace deepcap
