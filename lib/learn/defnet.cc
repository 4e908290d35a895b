#include "learn/defnet.h"

#include <torch/torch.h>

#include "core/error.h"
#include "learn/node_input.h"

namespace deepcap {
namespace {

constexpr int kNodeEmbedding = 16;
constexpr int kNodeHidden = 256;
constexpr int kFirstSampledLayer = 1;  // layer2: 1/8 of the crop

}  // namespace

DefNetImpl::DefNetImpl(ResNetDepth depth, int width, int num_nodes, int pose_channels,
                       bool node_head)
    : num_nodes_(num_nodes), pose_channels_(pose_channels) {
  if (num_nodes < 1) throw Error("DefNet: expected an embedded graph with at least one node");
  if (pose_channels < 0) throw Error("DefNet: expected a non-negative count of pose channels");
  backbone_ = register_module("backbone", ResNet(depth, width, 3 + pose_channels));
  head_ = register_module("head", torch::nn::Linear(backbone_->features(), 6 * num_nodes));
  if (node_head) {
    int sampled = 0;
    for (int l = kFirstSampledLayer; l < 4; ++l) sampled += backbone_->map_channels(l);
    node_embedding_ =
        register_parameter("node_embedding", torch::randn({num_nodes, kNodeEmbedding}));
    const int in = sampled + kNodeInputValues + kNodeEmbedding;
    node_mlp_ = register_module(
        "node_mlp", torch::nn::Sequential(torch::nn::Linear(in, kNodeHidden), torch::nn::ReLU(),
                                          torch::nn::Linear(kNodeHidden, kNodeHidden),
                                          torch::nn::ReLU(), torch::nn::Linear(kNodeHidden, 6)));
  }
  torch::NoGradGuard no_grad;
  head_->weight.zero_();
  head_->bias.zero_();
  if (node_head) {
    auto* last = node_mlp_->ptr(4)->as<torch::nn::LinearImpl>();
    last->weight.zero_();
    last->bias.zero_();
  }
}

void DefNetImpl::InitialiseBackboneFrom(ResNet& image_backbone) {
  torch::NoGradGuard no_grad;
  const auto from = image_backbone->named_parameters(true);
  for (auto& p : backbone_->named_parameters(true)) {
    const torch::Tensor& source = from[p.key()];
    if (source.sizes() == p.value().sizes()) {
      p.value().copy_(source);
    } else if (p.key() == "conv1.weight" && source.dim() == 4 && source.size(1) == 3 &&
               p.value().slice(1, 0, 3).sizes() == source.sizes()) {
      p.value().zero_();
      p.value().slice(1, 0, 3).copy_(source);
    } else {
      throw Error("DefNet: the backbone's " + p.key() + " does not fit the image-only one's");
    }
  }
  const auto from_buffers = image_backbone->named_buffers(true);
  for (auto& b : backbone_->named_buffers(true)) b.value().copy_(from_buffers[b.key()]);
}

std::vector<torch::Tensor> DefNetImpl::NodeHeadParameters() {
  if (!node_head()) return {};
  std::vector<torch::Tensor> p = node_mlp_->parameters();
  p.push_back(node_embedding_);
  return p;
}

std::vector<torch::Tensor> DefNetImpl::OtherParameters() {
  std::vector<torch::Tensor> p = backbone_->parameters();
  for (const torch::Tensor& t : head_->parameters()) p.push_back(t);
  return p;
}

torch::Tensor DefNetImpl::forward(torch::Tensor images, torch::Tensor node_inputs) {
  const int64_t angles = 3 * num_nodes_;
  if (!node_head()) {
    const torch::Tensor raw = head_(backbone_(images));
    return torch::cat({raw.slice(1, 0, angles), raw.slice(1, angles) * kDefNetTranslationUnitMm},
                      1);
  }
  const int64_t batch = images.size(0);
  if (!node_inputs.defined() ||
      node_inputs.sizes() != torch::IntArrayRef({batch, num_nodes_, kNodeInputValues}))
    throw Error("DefNet: a node head expects node inputs [B, K, " +
                std::to_string(kNodeInputValues) + "]");
  const std::vector<torch::Tensor> maps = backbone_->FeatureMaps(images);
  const torch::Tensor raw = head_(torch::adaptive_avg_pool2d(maps.back(), {1, 1}).flatten(1));
  // Each node's features: every sampled map read at its projection, [B, K, C].
  const torch::Tensor grid = node_inputs.slice(2, 0, 2).unsqueeze(2);  // [B, K, 1, 2]
  std::vector<torch::Tensor> features;
  namespace F = torch::nn::functional;
  for (size_t l = kFirstSampledLayer; l < maps.size(); ++l)
    features.push_back(
        F::grid_sample(maps[l], grid,
                       F::GridSampleFuncOptions().padding_mode(torch::kZeros).align_corners(false))
            .squeeze(3)
            .transpose(1, 2));
  features.push_back(node_inputs);
  features.push_back(node_embedding_.unsqueeze(0).expand({batch, num_nodes_, kNodeEmbedding}));
  const torch::Tensor per_node = node_mlp_->forward(torch::cat(features, 2));  // [B, K, 6]
  const torch::Tensor camera_from_rest =
      node_inputs.slice(2, 2, 11).reshape({batch, num_nodes_, 3, 3});
  const torch::Tensor translation_in_rest =
      torch::matmul(camera_from_rest.transpose(2, 3), per_node.slice(2, 3, 6).unsqueeze(3))
          .squeeze(3);
  const torch::Tensor a =
      raw.slice(1, 0, angles) + per_node.slice(2, 0, 3).reshape({batch, angles});
  const torch::Tensor t = raw.slice(1, angles) + translation_in_rest.reshape({batch, angles});
  return torch::cat({a, t * kDefNetTranslationUnitMm}, 1);
}

}  // namespace deepcap
