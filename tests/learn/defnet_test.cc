// DefNet's network: it starts at the undeformed template, and a pose-conditioned one starts as
// the image-only backbone it is initialised from, its pose channels unheard until trained.
#include "learn/defnet.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/error.h"

namespace deepcap {
namespace {

TEST(DefNet, StartsAtTheUndeformedTemplate) {
  torch::manual_seed(2);
  DefNet net(ResNetDepth::k18, 4, 10);
  net->eval();
  const torch::Tensor out = net->forward(torch::randn({2, 3, 32, 32}));
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{2, 60}));
  EXPECT_EQ(out.abs().max().item<double>(), 0.0);
  EXPECT_THROW(DefNet(ResNetDepth::k18, 4, 0), Error);
}

TEST(DefNet, PoseConditionedStartsAsTheImageBackboneItIsInitialisedFrom) {
  torch::manual_seed(3);
  ResNet image_only(ResNetDepth::k18, 4);
  {
    torch::NoGradGuard no_grad;  // batch-norm statistics unlike the defaults
    for (auto& b : image_only->named_buffers(true))
      if (b.key().find("running_mean") != std::string::npos) b.value().normal_(0, 0.1);
  }
  DefNet net(ResNetDepth::k18, 4, 10, 4);
  EXPECT_EQ(net->pose_channels(), 4);
  net->InitialiseBackboneFrom(image_only);
  image_only->eval();
  net->eval();
  const torch::Tensor image = torch::randn({2, 3, 32, 32});
  const torch::Tensor pose = torch::rand({2, 4, 32, 32});
  const torch::Tensor features = net->backbone()->forward(torch::cat({image, pose}, 1));
  EXPECT_LT((features - image_only->forward(image)).abs().max().item<double>(), 1e-5);
  EXPECT_EQ(net->forward(torch::cat({image, pose}, 1)).sizes(), (std::vector<int64_t>{2, 60}));
  {
    torch::NoGradGuard no_grad;  // once the pose weights are non-zero, the pose is heard
    for (auto& p : net->backbone()->named_parameters(true))
      if (p.key() == "conv1.weight") p.value().slice(1, 3).normal_(0, 0.1);
  }
  EXPECT_GT((net->backbone()->forward(torch::cat({image, pose}, 1)) - features)
                .abs()
                .max()
                .item<double>(),
            1e-4);
  ResNet narrower(ResNetDepth::k18, 2);
  EXPECT_THROW(net->InitialiseBackboneFrom(narrower), Error);
}

}  // namespace
}  // namespace deepcap
