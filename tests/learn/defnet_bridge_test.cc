// DefNet's loss through the Ceres -> LibTorch bridge on the DDC actor in the 14-camera ring:
// L_sil + L_kpg + L_arap at each sample's given pose, differentiated w.r.t. the network's A, T
// outputs; and the camera subset (an empty distance field is a camera without a silhouette).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <random>

#include "learn/defnet.h"
#include "learn/energy_bridge.h"
#include "losses/ddc_frame_scene.h"
#include "losses/keypoint_scene.h"

namespace deepcap {
namespace {

class DefNetBridgeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = testing::DdcFrameScene::Get();
    if (!scene_) GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
    std::mt19937 rng(11);
    for (int camera : {0, 5, 9}) {  // deformed truths seen from the ring, posed for camera c
      FrameState truth(*scene_->character, scene_->graph.get(), *scene_->rig);
      truth.parameters().dofs() = scene_->pose;
      truth.Update();
      const Eigen::Vector3d centre = testing::Centroid(truth.vertices_in_world());
      const RigidTransformd world_from_model = ModelFrameOfCamera(scene_->rig->cameras[camera]);
      truth.SetWorldFromModel(world_from_model);
      std::normal_distribution<double> n;
      for (double& a : truth.parameters().node_euler()) a = 0.03 * n(rng);
      for (double& t : truth.parameters().node_translation()) t = 5.0 * n(rng);
      truth.Update();
      translations_.push_back(centre - testing::Centroid(truth.vertices_in_world()));
      truth.parameters().translation() = translations_.back();
      FrameObservations o = scene_->Observe(&truth, 2.0);
      o.world_from_model = world_from_model;
      o.input_camera = camera;
      observations_.push_back(std::move(o));
    }
    weights_.arap = 0.1;
    layout_.silhouette_rows = 4;
    pool_ = std::make_unique<EnergyPool>(
        [&] {
          return std::make_unique<FrameEnergy>(*scene_->character, scene_->graph.get(),
                                               *scene_->rig, observations_[0], weights_,
                                               kDeformationTerms, layout_);
        },
        2);
    for (size_t s = 0; s < observations_.size(); ++s) {
      EnergySample sample;
      sample.observations = &observations_[s];
      sample.dofs = scene_->pose.data();
      sample.translation = translations_[s].data();
      samples_.push_back(sample);
    }
    const int outputs = 6 * scene_->graph->NumNodes();
    bridge_.groups = kDeformationGroups;
    for (int j = 0; j < outputs; ++j) bridge_.indices.push_back(j);
  }

  int Nodes() const { return scene_->graph->NumNodes(); }

  // A small random deformation per sample: [samples, 6K], double.
  torch::Tensor Outputs(int seed) const {
    torch::manual_seed(seed);
    const int64_t k = Nodes();
    const torch::Tensor a = 0.02 * torch::randn({3, 3 * k}, torch::kDouble);
    const torch::Tensor t = 3.0 * torch::randn({3, 3 * k}, torch::kDouble);
    return torch::cat({a, t}, 1);
  }

  double Loss(const torch::Tensor& outputs) {
    torch::NoGradGuard no_grad;
    return EnergyLoss(outputs, samples_, bridge_, pool_.get()).item<double>();
  }

  // Output columns of the nodes of some camera-0 boundary vertices and of some landmarks.
  std::vector<int> Columns(const torch::Tensor& outputs) {
    FrameEnergy energy(*scene_->character, scene_->graph.get(), *scene_->rig, observations_[0],
                       weights_, kDeformationTerms, layout_);
    SetSample(0, outputs, &energy);
    energy.Evaluate(0, nullptr);
    const EmbeddedGraph& graph = *scene_->graph;
    const std::vector<int>& boundary = energy.state().boundary(0);
    std::vector<int> columns;
    for (size_t b = 0; b < boundary.size() && columns.size() < 12; b += boundary.size() / 6 + 1) {
      const int k = graph.vertex_node[graph.vertex_begin[boundary[b]]];
      columns.push_back(3 * k + b % 3);
      columns.push_back(3 * Nodes() + 3 * k + b % 3);
    }
    for (int m = 0; m < 4; ++m) columns.push_back(3 * Nodes() + 3 * graph.landmark_node[m] + m);
    return columns;
  }

  void SetSample(int s, const torch::Tensor& outputs, FrameEnergy* energy) const {
    FrameParameters& p = energy->parameters();
    p.dofs() = scene_->pose;
    p.translation() = translations_[s];
    const torch::Tensor row = outputs[s].contiguous();
    const double* v = row.data_ptr<double>();
    for (int j = 0; j < 3 * Nodes(); ++j) {
      p.node_euler()[j] = v[j];
      p.node_translation()[j] = v[3 * Nodes() + j];
    }
  }

  const testing::DdcFrameScene* scene_ = nullptr;
  std::vector<FrameObservations> observations_;
  std::vector<Eigen::Vector3d> translations_;
  LossWeights weights_;
  LossLayout layout_;
  std::unique_ptr<EnergyPool> pool_;
  std::vector<EnergySample> samples_;
  BridgeLayout bridge_;
};

TEST_F(DefNetBridgeTest, GradientMatchesCentralDifferencesThroughTheOutputs) {
  torch::Tensor outputs = Outputs(3).requires_grad_(true);
  const torch::Tensor loss = EnergyLoss(outputs, samples_, bridge_, pool_.get());
  loss.backward();
  const torch::Tensor gradient = outputs.grad();
  ASSERT_TRUE(gradient.defined());
  int nonzero = 0;
  const std::vector<int> columns = Columns(outputs.detach());
  for (int s = 0; s < 3; ++s) {
    for (size_t c = s; c < columns.size(); c += 3) {
      const int j = columns[c];
      const double h = 1e-6;
      torch::Tensor plus = outputs.detach().clone(), minus = outputs.detach().clone();
      plus[s][j] += h;
      minus[s][j] -= h;
      const double fd = (Loss(plus) - Loss(minus)) / (2 * h);
      const double g = gradient[s][j].item<double>();
      EXPECT_NEAR(g, fd, 1e-4 * std::max(1.0, std::abs(fd)) + 1e-14 * loss.item<double>() / h)
          << "sample " << s << ", column " << j;
      nonzero += g != 0.0;
    }
  }
  EXPECT_GE(nonzero, 6);
}

TEST_F(DefNetBridgeTest, LossIsTheMeanOfEachSamplesFrameEnergy) {
  const torch::Tensor outputs = Outputs(5);
  BridgeResult result;
  const double loss = EnergyLoss(outputs, samples_, bridge_, pool_.get(), &result).item<double>();
  double sum = 0;
  for (size_t s = 0; s < samples_.size(); ++s) {
    FrameEnergy energy(*scene_->character, scene_->graph.get(), *scene_->rig, observations_[s],
                       weights_, kDeformationTerms, layout_);
    energy.state().SetWorldFromModel(observations_[s].world_from_model);
    SetSample(static_cast<int>(s), outputs, &energy);
    const double cost = energy.Evaluate(kDeformationGroups, nullptr);
    EXPECT_EQ(result.evaluation.costs[s], cost);
    for (int t = 0; t < 3; ++t) EXPECT_GT(result.evaluation.term_costs(s, t), 0.0) << "term " << t;
    sum += cost;
  }
  EXPECT_NEAR(loss, sum / samples_.size(), 1e-12 * sum);
}

TEST_F(DefNetBridgeTest, OneOptimiserStepOfDefNetLowersTheLoss) {
  torch::manual_seed(6);
  DefNet net(ResNetDepth::k18, 4, Nodes());
  const torch::Tensor images = torch::randn({3, 3, 32, 32});
  {
    torch::NoGradGuard no_grad;  // the undeformed template to start with
    EXPECT_EQ(net->forward(images).abs().max().item<double>(), 0.0);
  }
  torch::optim::SGD optimiser(net->parameters(), torch::optim::SGDOptions(1.0));
  torch::Tensor loss = EnergyLoss(net->forward(images), samples_, bridge_, pool_.get());
  loss.backward();
  double squared = 0;
  for (const torch::Tensor& p : net->parameters())
    if (p.grad().defined()) squared += p.grad().pow(2).sum().item<double>();
  ASSERT_GT(squared, 0.0);
  const double before = loss.item<double>();
  static_cast<torch::optim::SGDOptions&>(optimiser.param_groups()[0].options())
      .lr(0.01 * before / squared);
  optimiser.step();
  const double after =
      EnergyLoss(net->forward(images), samples_, bridge_, pool_.get()).item<double>();
  EXPECT_LT(after, before);
}

TEST_F(DefNetBridgeTest, TranslationOutputsAreInTheirUnit) {
  DefNet net(ResNetDepth::k18, 4, Nodes());
  torch::NoGradGuard no_grad;
  for (auto& p : net->named_parameters())
    if (p.key() == "head.bias") p.value().fill_(1.0);
  const torch::Tensor out = net->forward(torch::randn({2, 3, 32, 32}));
  ASSERT_EQ(out.size(1), 6 * Nodes());
  EXPECT_EQ(out.slice(1, 0, 3 * Nodes()).min().item<double>(), 1.0);
  EXPECT_EQ(out.slice(1, 3 * Nodes()).max().item<double>(), kDefNetTranslationUnitMm);
}

TEST_F(DefNetBridgeTest, AnEmptyDistanceFieldIsACameraWithoutSilhouette) {
  // Camera 4 left out of sample 0: its distance field empty and its detections missing in the
  // ring, against the same sample on the ring without camera 4.
  const int left_out = 4;
  FrameObservations without = observations_[0];
  without.distance_fields[left_out] = DistanceField();
  for (Eigen::Vector3d& k : without.keypoints[left_out]) k.z() = 0.0;
  Rig smaller;
  FrameObservations fewer = observations_[0];
  fewer.distance_fields.clear();
  fewer.keypoints.clear();
  for (int c = 0; c < scene_->rig->Size(); ++c) {
    if (c == left_out) continue;
    smaller.cameras.push_back(scene_->rig->cameras[c]);
    fewer.distance_fields.push_back(observations_[0].distance_fields[c]);
    fewer.keypoints.push_back(observations_[0].keypoints[c]);
  }
  const torch::Tensor outputs = Outputs(8);
  double costs[2];
  int i = 0;
  for (auto [rig, o] : {std::pair{scene_->rig.get(), &without}, std::pair{&smaller, &fewer}}) {
    FrameEnergy energy(*scene_->character, scene_->graph.get(), *rig, *o, weights_,
                       kDeformationTerms, layout_);
    energy.state().SetWorldFromModel(o->world_from_model);
    SetSample(0, outputs, &energy);
    costs[i++] = energy.Evaluate(kDeformationGroups, nullptr);
  }
  EXPECT_NEAR(costs[0], costs[1], 1e-9 * costs[1]);
  FrameEnergy full(*scene_->character, scene_->graph.get(), *scene_->rig, observations_[0],
                   weights_, kDeformationTerms, layout_);
  full.state().SetWorldFromModel(observations_[0].world_from_model);
  SetSample(0, outputs, &full);
  EXPECT_GT(full.Evaluate(kDeformationGroups, nullptr), costs[0]);
}

}  // namespace
}  // namespace deepcap
