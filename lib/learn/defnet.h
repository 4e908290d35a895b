// DefNet (Sec. 3.3): a ResNet backbone and one fully connected layer to the embedded graph's
// deformation, A (per node, Euler ZYX angles, rad) and T (per node, translation, mm), in the
// template's rest frame, before skinning (Eq. 9). The head starts at zero, weights and bias: the
// undeformed template. Its T outputs are in units of kDefNetTranslationUnitMm, so that Adam's
// steps of ~lr per weight move the surface by millimetres, not by hundredths of one.
// A pose-conditioned DefNet (pose_channels > 0, learn/pose_input.h) takes the crop's three
// channels followed by pose_channels more.
// A node head (node_head) adds to the global head's output one computed per node: the backbone's
// layer2-4 maps sampled bilinearly at the node's projection in the crop (learn/node_input.h),
// with its camera_from_rest rotation, relative depth and a learned per-node embedding, through an
// MLP shared by all nodes whose last layer starts at zero. It writes A in the rest frame and T in
// the camera's, turned into the rest frame by the node's rotation (T_rest = R^T T_camera).
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/pimpl.h>

#include <string>

#include "learn/resnet.h"

namespace deepcap {

constexpr double kDefNetTranslationUnitMm = 10.0;

class DefNetImpl final : public torch::nn::Module {
 public:
  DefNetImpl(ResNetDepth depth, int width, int num_nodes, int pose_channels = 0,
             bool node_head = false);
  // [B, 3 + pose_channels, H, W] -> [B, 6K]: A_0..A_{K-1} (rad), then T_0..T_{K-1} (mm),
  // FrameParameters' order. A node head also needs `node_inputs`, [B, K, kNodeInputValues].
  torch::Tensor forward(torch::Tensor images, torch::Tensor node_inputs = {});
  int num_nodes() const { return num_nodes_; }
  int pose_channels() const { return pose_channels_; }
  bool node_head() const { return !node_mlp_.is_empty(); }
  ResNet& backbone() { return backbone_; }
  // The node head's parameters (its MLP and embedding; empty without one), and all the others.
  std::vector<torch::Tensor> NodeHeadParameters();
  std::vector<torch::Tensor> OtherParameters();
  // The backbone's weights from an image-only one of the same depth and width (PoseNet's); the
  // first convolution's pose channels start at zero, so the pose input starts unheard.
  void InitialiseBackboneFrom(ResNet& image_backbone);

 private:
  ResNet backbone_{nullptr};
  torch::nn::Linear head_{nullptr};
  torch::Tensor node_embedding_;             // [K, kNodeEmbedding]
  torch::nn::Sequential node_mlp_{nullptr};  // per node: features -> A (3), T_camera (3)
  int num_nodes_ = 0;
  int pose_channels_ = 0;
};
TORCH_MODULE(DefNet);

}  // namespace deepcap
