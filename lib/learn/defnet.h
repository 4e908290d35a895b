// DefNet (Sec. 3.3): a ResNet backbone and one fully connected layer to the embedded graph's
// deformation, A (per node, Euler ZYX angles, rad) and T (per node, translation, mm), in the
// template's rest frame, before skinning (Eq. 9). The head starts at zero, weights and bias: the
// undeformed template. Its T outputs are in units of kDefNetTranslationUnitMm, so that Adam's
// steps of ~lr per weight move the surface by millimetres, not by hundredths of one.
// A pose-conditioned DefNet (pose_channels > 0, learn/pose_input.h) takes the crop's three
// channels followed by pose_channels more.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/pimpl.h>

#include <string>

#include "learn/resnet.h"

namespace deepcap {

constexpr double kDefNetTranslationUnitMm = 10.0;

class DefNetImpl final : public torch::nn::Module {
 public:
  DefNetImpl(ResNetDepth depth, int width, int num_nodes, int pose_channels = 0);
  // [B, 3 + pose_channels, H, W] -> [B, 6K]: A_0..A_{K-1} (rad), then T_0..T_{K-1} (mm),
  // FrameParameters' order.
  torch::Tensor forward(torch::Tensor images);
  int num_nodes() const { return num_nodes_; }
  int pose_channels() const { return pose_channels_; }
  ResNet& backbone() { return backbone_; }
  // The backbone's weights from an image-only one of the same depth and width (PoseNet's); the
  // first convolution's pose channels start at zero, so the pose input starts unheard.
  void InitialiseBackboneFrom(ResNet& image_backbone);

 private:
  ResNet backbone_{nullptr};
  torch::nn::Linear head_{nullptr};
  int num_nodes_ = 0;
  int pose_channels_ = 0;
};
TORCH_MODULE(DefNet);

}  // namespace deepcap
