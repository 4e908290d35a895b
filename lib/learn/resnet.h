// ResNet backbones (He et al. 2016) written with torch::nn, since Debian ships no torchvision
// C++: ResNet-18 and -34 (basic blocks) and ResNet-50 (bottlenecks), batch norm, Kaiming
// initialisation, torchvision's layer names and shapes (so a state dict saved from torchvision
// loads). The classifier is left out: forward() returns the globally pooled features [B, C].
// `width` scales every layer's channels (64 in the paper's networks; small in tests).
// In a data-parallel run, SynchroniseBatchNorm makes every batch norm use the statistics of all
// processes' batches (learn/sync_batch_norm.h).
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/batchnorm.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/pimpl.h>

#include <memory>
#include <string>
#include <vector>

#include "learn/sync_batch_norm.h"

namespace deepcap {

enum class ResNetDepth { k18, k34, k50 };

// "resnet18", "resnet34" or "resnet50"; Error otherwise.
ResNetDepth ParseResNetDepth(const std::string& name);

class ResNetImpl final : public torch::nn::Module {
 public:
  explicit ResNetImpl(ResNetDepth depth, int width = 64, int in_channels = 3);
  torch::Tensor forward(torch::Tensor images);  // [B, in_channels, H, W] -> [B, features()]
  // The outputs of layer1 .. layer4 ([B, map_channels(l), H / 2^(l + 2), W / 2^(l + 2)]); the
  // last one pooled is forward's.
  std::vector<torch::Tensor> FeatureMaps(torch::Tensor images);
  int features() const { return features_; }
  int map_channels(int layer) const { return map_channels_[layer]; }
  // Training-mode batch norms over the processes whose statistics `sum` adds (an empty function:
  // this process's batch alone, the default). `sum` is kept and called from forward and backward.
  void SynchroniseBatchNorm(ProcessSum sum);

 private:
  torch::nn::Conv2d conv1_{nullptr};
  torch::nn::BatchNorm2d bn1_{nullptr};
  torch::nn::Sequential layers_[4];
  int features_ = 0;
  int map_channels_[4] = {0, 0, 0, 0};
  std::shared_ptr<ProcessSum> sync_;  // shared with the blocks
};
TORCH_MODULE(ResNet);

}  // namespace deepcap
