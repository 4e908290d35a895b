// DefNet's network: it starts at the undeformed template, a pose-conditioned one starts as the
// image-only backbone it is initialised from, its pose channels unheard until trained, and a
// node head reads each node's output from where the node lies and turns its T into the rest frame.
#include "learn/defnet.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/error.h"
#include "learn/node_input.h"
#include "learn/training_checkpoint.h"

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

// Per node: uniform projections in the crop, random rotations, small depths.
torch::Tensor RandomNodeInputs(int batch, int nodes) {
  torch::Tensor inputs = torch::zeros({batch, nodes, kNodeInputValues});
  inputs.slice(2, 0, 2).uniform_(-1, 1);
  const torch::Tensor q = std::get<0>(torch::linalg_qr(torch::randn({batch, nodes, 3, 3})));
  inputs.slice(2, 2, 11).copy_(q.reshape({batch, nodes, 9}));
  inputs.slice(2, 11, 12).normal_(0, 0.1);
  return inputs;
}

torch::nn::LinearImpl& LastNodeLayer(DefNet& net) {
  for (auto& m : net->named_modules())
    if (m.key() == "node_mlp.4") return *m.value()->as<torch::nn::LinearImpl>();
  throw Error("no node_mlp.4");
}

TEST(DefNet, NodeHeadStartsAtTheUndeformedTemplateAndNeedsNodeInputs) {
  torch::manual_seed(4);
  DefNet net(ResNetDepth::k18, 4, 10, 0, true);
  EXPECT_TRUE(net->node_head());
  net->eval();
  const torch::Tensor images = torch::randn({2, 3, 64, 64});
  const torch::Tensor out = net->forward(images, RandomNodeInputs(2, 10));
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{2, 60}));
  EXPECT_EQ(out.abs().max().item<double>(), 0.0);
  EXPECT_THROW(net->forward(images), Error);
  EXPECT_THROW(net->forward(images, RandomNodeInputs(2, 9)), Error);
}

TEST(DefNet, NodeHeadOutputsOfANodeDependOnWhereThatNodeLies) {
  torch::manual_seed(5);
  DefNet net(ResNetDepth::k18, 4, 10, 0, true);
  {
    torch::NoGradGuard no_grad;
    LastNodeLayer(net).weight.normal_(0, 0.1);
  }
  net->eval();
  const torch::Tensor images = torch::randn({2, 3, 64, 64});
  const torch::Tensor inputs = RandomNodeInputs(2, 10);
  const torch::Tensor before = net->forward(images, inputs).reshape({2, 2, 10, 3});
  torch::Tensor moved = inputs.clone();
  moved.index_put_({0, 3, 0}, inputs.index({0, 3, 0}).item<float>() > 0 ? -0.7 : 0.7);
  torch::Tensor change = (net->forward(images, moved).reshape({2, 2, 10, 3}) - before).abs();
  EXPECT_GT(change.index({0, torch::indexing::Slice(), 3}).max().item<double>(), 1e-6);
  change.index_put_({0, torch::indexing::Slice(), 3}, 0);
  EXPECT_EQ(change.max().item<double>(), 0.0);  // the other nodes and samples are untouched
}

TEST(DefNet, NodeHeadTurnsItsCameraFrameTranslationIntoTheRestFrame) {
  torch::manual_seed(6);
  DefNet net(ResNetDepth::k18, 4, 10, 0, true);
  const torch::Tensor in_camera = torch::tensor({0.0f, 0.0f, 0.0f, 1.5f, -0.5f, 2.0f});
  {
    torch::NoGradGuard no_grad;
    LastNodeLayer(net).bias.copy_(in_camera);  // every node: A = 0, T_camera = (1.5, -0.5, 2)
  }
  net->eval();
  const torch::Tensor inputs = RandomNodeInputs(2, 10);
  const torch::Tensor out = net->forward(torch::randn({2, 3, 64, 64}), inputs);
  EXPECT_EQ(out.slice(1, 0, 30).abs().max().item<double>(), 0.0);
  const torch::Tensor rotations = inputs.slice(2, 2, 11).reshape({2, 10, 3, 3});
  const torch::Tensor expected =
      torch::matmul(rotations.transpose(2, 3), in_camera.slice(0, 3).reshape({3, 1})).squeeze(3) *
      kDefNetTranslationUnitMm;
  EXPECT_LT((out.slice(1, 30).reshape({2, 10, 3}) - expected).abs().max().item<double>(), 1e-4);
}

TEST(DefNet, NodeHeadParametersLearnInAGroupOfTheirOwn) {
  DefNet net(ResNetDepth::k18, 4, 10, 0, true);
  const std::vector<torch::Tensor> node = net->NodeHeadParameters(), other = net->OtherParameters();
  EXPECT_EQ(node.size(), 7u);  // three layers' weights and biases, the embedding
  EXPECT_EQ(node.size() + other.size(), net->parameters().size());
  for (const torch::Tensor& a : node)
    for (const torch::Tensor& b : other) EXPECT_FALSE(a.is_same(b));
  EXPECT_TRUE(DefNet(ResNetDepth::k18, 4, 10)->NodeHeadParameters().empty());

  torch::optim::Adam adam(
      {torch::optim::OptimizerParamGroup(other), torch::optim::OptimizerParamGroup(node)},
      torch::optim::AdamOptions(1.0));
  SetAdamLearningRate(adam, 0.01, {1.0, 10.0});
  auto rate = [&](int g) {
    return static_cast<torch::optim::AdamOptions&>(adam.param_groups()[g].options()).lr();
  };
  EXPECT_DOUBLE_EQ(rate(0), 0.01);
  EXPECT_DOUBLE_EQ(rate(1), 0.1);
  SetAdamLearningRate(adam, 0.02);
  EXPECT_DOUBLE_EQ(rate(1), 0.02);
}

}  // namespace
}  // namespace deepcap
