#include "learn/defnet.h"

#include <torch/torch.h>

#include "core/error.h"

namespace deepcap {

DefNetImpl::DefNetImpl(ResNetDepth depth, int width, int num_nodes) : num_nodes_(num_nodes) {
  if (num_nodes < 1) throw Error("DefNet: expected an embedded graph with at least one node");
  backbone_ = register_module("backbone", ResNet(depth, width));
  head_ = register_module("head", torch::nn::Linear(backbone_->features(), 6 * num_nodes));
  torch::NoGradGuard no_grad;
  head_->weight.zero_();
  head_->bias.zero_();
}

torch::Tensor DefNetImpl::forward(torch::Tensor images) {
  const torch::Tensor raw = head_(backbone_(images));
  const int64_t angles = 3 * num_nodes_;
  return torch::cat({raw.slice(1, 0, angles), raw.slice(1, angles) * kDefNetTranslationUnitMm}, 1);
}

}  // namespace deepcap
