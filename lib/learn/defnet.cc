#include "learn/defnet.h"

#include <torch/torch.h>

#include "core/error.h"

namespace deepcap {

DefNetImpl::DefNetImpl(ResNetDepth depth, int width, int num_nodes, int pose_channels)
    : num_nodes_(num_nodes), pose_channels_(pose_channels) {
  if (num_nodes < 1) throw Error("DefNet: expected an embedded graph with at least one node");
  if (pose_channels < 0) throw Error("DefNet: expected a non-negative count of pose channels");
  backbone_ = register_module("backbone", ResNet(depth, width, 3 + pose_channels));
  head_ = register_module("head", torch::nn::Linear(backbone_->features(), 6 * num_nodes));
  torch::NoGradGuard no_grad;
  head_->weight.zero_();
  head_->bias.zero_();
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

torch::Tensor DefNetImpl::forward(torch::Tensor images) {
  const torch::Tensor raw = head_(backbone_(images));
  const int64_t angles = 3 * num_nodes_;
  return torch::cat({raw.slice(1, 0, angles), raw.slice(1, angles) * kDefNetTranslationUnitMm}, 1);
}

}  // namespace deepcap
