#include "learn/resnet.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/error.h"
#include "learn/posenet.h"
#include "test_data.h"

namespace deepcap {
namespace {

int64_t Parameters(torch::nn::Module& module) {
  int64_t count = 0;
  for (const torch::Tensor& p : module.parameters()) count += p.numel();
  return count;
}

// torchvision's counts less the 1000-way classifier (512 * 1000 + 1000, 2048 * 1000 + 1000).
TEST(ResNet, ParameterCountsMatchTorchvision) {
  ResNet r18(ResNetDepth::k18), r34(ResNetDepth::k34), r50(ResNetDepth::k50);
  EXPECT_EQ(Parameters(*r18), 11689512 - 513000);
  EXPECT_EQ(Parameters(*r34), 21797672 - 513000);
  EXPECT_EQ(Parameters(*r50), 25557032 - 2049000);
  EXPECT_EQ(r18->features(), 512);
  EXPECT_EQ(r50->features(), 2048);
  EXPECT_EQ(ParseResNetDepth("resnet34"), ResNetDepth::k34);
  EXPECT_THROW(ParseResNetDepth("vgg16"), Error);
}

TEST(ResNet, NarrowNetworkPoolsToItsFeatures) {
  torch::manual_seed(1);
  ResNet net(ResNetDepth::k50, 4);
  const torch::Tensor features = net->forward(torch::randn({2, 3, 40, 48}));
  EXPECT_EQ(features.sizes(), (std::vector<int64_t>{2, 4 * 8 * 4}));
  EXPECT_TRUE(torch::isfinite(features).all().item<bool>());
  // Kaiming initialisation: conv1's weights have std sqrt(2 / fan_out).
  const double expected = std::sqrt(2.0 / (4 * 7 * 7));
  const double std = net->named_parameters()["conv1.weight"].std().item<double>();
  EXPECT_NEAR(std, expected, 0.15 * expected);
}

TEST(PoseNet, StartsAtTheMeanPoseAndRoundTripsThroughAFile) {
  torch::manual_seed(2);
  const std::vector<double> mean = {0.1, -0.2, 0.3};
  PoseNet net(ResNetDepth::k18, 4, mean);
  net->eval();
  const torch::Tensor images = torch::randn({2, 3, 32, 32});
  const torch::Tensor out = net->forward(images);
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{2, 3}));
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(out[0][j].item<double>(), mean[j], 0.05) << "output " << j;
  const std::string path = testing::TempDir("posenet") + "/posenet.pt";
  torch::save(net, path);
  PoseNet loaded(ResNetDepth::k18, 4, std::vector<double>(3, 0.0));
  torch::load(loaded, path);
  loaded->eval();
  EXPECT_TRUE(torch::equal(loaded->forward(images), out));
  EXPECT_THROW(PoseNet(ResNetDepth::k18, 4, std::vector<double>()), Error);
}

}  // namespace
}  // namespace deepcap
