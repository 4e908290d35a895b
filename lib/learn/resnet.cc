#include "learn/resnet.h"

#include <torch/nn/functional.h>
#include <torch/nn/init.h>

#include "core/error.h"
#include "learn/sync_batch_norm.h"

namespace deepcap {
namespace {

namespace nn = torch::nn;

nn::Conv2d Conv(int in, int out, int kernel, int stride) {
  return nn::Conv2d(
      nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2).bias(false));
}

// Basic block (two 3x3 convolutions) or bottleneck (1x1, 3x3, 1x1 with 4x expansion), with the
// projection shortcut when the shape changes.
class BlockImpl final : public nn::Module {
 public:
  BlockImpl(int in, int planes, int stride, bool bottleneck, std::shared_ptr<ProcessSum> sync)
      : bottleneck_(bottleneck), sync_(std::move(sync)) {
    const int out = bottleneck ? 4 * planes : planes;
    if (bottleneck) {
      conv1 = register_module("conv1", Conv(in, planes, 1, 1));
      conv2 = register_module("conv2", Conv(planes, planes, 3, stride));
      conv3 = register_module("conv3", Conv(planes, out, 1, 1));
      bn3 = register_module("bn3", nn::BatchNorm2d(out));
    } else {
      conv1 = register_module("conv1", Conv(in, planes, 3, stride));
      conv2 = register_module("conv2", Conv(planes, planes, 3, 1));
    }
    bn1 = register_module("bn1", nn::BatchNorm2d(planes));
    bn2 = register_module("bn2", nn::BatchNorm2d(planes));
    if (stride != 1 || in != out) {
      downsample = register_module("downsample",
                                   nn::Sequential(Conv(in, out, 1, stride), nn::BatchNorm2d(out)));
    }
  }

  torch::Tensor forward(torch::Tensor x) {
    torch::Tensor y = torch::relu(SyncBatchNorm(*bn1, conv1(x), *sync_));
    y = SyncBatchNorm(*bn2, conv2(y), *sync_);
    if (bottleneck_) y = SyncBatchNorm(*bn3, conv3(torch::relu(y)), *sync_);
    torch::Tensor shortcut = x;
    if (downsample) {
      shortcut = SyncBatchNorm(*downsample->ptr(1)->as<nn::BatchNorm2dImpl>(),
                               downsample->ptr(0)->as<nn::Conv2dImpl>()->forward(x), *sync_);
    }
    return torch::relu(y + shortcut);
  }

  nn::Conv2d conv1{nullptr}, conv2{nullptr}, conv3{nullptr};
  nn::BatchNorm2d bn1{nullptr}, bn2{nullptr}, bn3{nullptr};
  nn::Sequential downsample{nullptr};

 private:
  bool bottleneck_;
  std::shared_ptr<ProcessSum> sync_;  // the ResNet's (empty: per-process statistics)
};
TORCH_MODULE(Block);

}  // namespace

ResNetDepth ParseResNetDepth(const std::string& name) {
  if (name == "resnet18") return ResNetDepth::k18;
  if (name == "resnet34") return ResNetDepth::k34;
  if (name == "resnet50") return ResNetDepth::k50;
  throw Error("expected a backbone resnet18, resnet34 or resnet50, found '" + name + "'");
}

ResNetImpl::ResNetImpl(ResNetDepth depth, int width, int in_channels)
    : sync_(std::make_shared<ProcessSum>()) {
  if (width < 1 || in_channels < 1) throw Error("ResNet: expected a positive width and channels");
  const bool bottleneck = depth == ResNetDepth::k50;
  const int blocks[3][4] = {{2, 2, 2, 2}, {3, 4, 6, 3}, {3, 4, 6, 3}};
  const int* counts = blocks[static_cast<int>(depth)];
  conv1_ = register_module(
      "conv1",
      nn::Conv2d(nn::Conv2dOptions(in_channels, width, 7).stride(2).padding(3).bias(false)));
  bn1_ = register_module("bn1", nn::BatchNorm2d(width));
  int in = width;
  for (int l = 0; l < 4; ++l) {
    const int planes = width << l;
    for (int b = 0; b < counts[l]; ++b) {
      layers_[l]->push_back(Block(in, planes, b == 0 && l > 0 ? 2 : 1, bottleneck, sync_));
      in = bottleneck ? 4 * planes : planes;
    }
    map_channels_[l] = in;
    register_module("layer" + std::to_string(l + 1), layers_[l]);
  }
  features_ = in;
  for (auto& module : modules(/*include_self=*/false)) {
    if (auto* conv = module->as<nn::Conv2d>()) {
      nn::init::kaiming_normal_(conv->weight, 0.0, torch::kFanOut, torch::kReLU);
    } else if (auto* bn = module->as<nn::BatchNorm2d>()) {
      nn::init::ones_(bn->weight);
      nn::init::zeros_(bn->bias);
    }
  }
}

std::vector<torch::Tensor> ResNetImpl::FeatureMaps(torch::Tensor images) {
  torch::Tensor x = torch::relu(SyncBatchNorm(*bn1_, conv1_(images), *sync_));
  x = torch::max_pool2d(x, 3, 2, 1);
  std::vector<torch::Tensor> maps;
  for (auto& layer : layers_) maps.push_back(x = layer->forward(x));
  return maps;
}

torch::Tensor ResNetImpl::forward(torch::Tensor images) {
  return torch::adaptive_avg_pool2d(FeatureMaps(images).back(), {1, 1}).flatten(1);
}

void ResNetImpl::SynchroniseBatchNorm(ProcessSum sum) { *sync_ = std::move(sum); }

}  // namespace deepcap
