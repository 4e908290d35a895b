// PoseNet (Sec. 3.2): a ResNet backbone and one fully connected layer to the DOFs MVBL solves
// (theta and the root rotation alpha). alpha is parametrised by the skeleton's own root Euler
// DOFs, read relative to the input camera (the energy's world_from_model = R_c'^T, with the
// half turn of ModelFrameOfCamera that stands the rest pose upright before the camera): the losses'
// Jacobians are then the network's output gradient as they are, and the head stays linear in
// the DOF units the limits are written in. Prismatic DOFs (the root translation, which the global
// alignment replaces, and the bone scales) are not outputs: they stay at the rest values.
// The head's bias starts at the mean training pose and its weights near zero, so training starts
// from a plausible pose.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/pimpl.h>

#include <string>
#include <vector>

#include "learn/resnet.h"
#include "model/skeleton.h"

namespace deepcap {

// The DOFs PoseNet regresses: all but those driving prismatic joints, in DOF order.
std::vector<int> RegressedDofs(const Skeleton& skeleton);

class PoseNetImpl final : public torch::nn::Module {
 public:
  // `mean_pose`: the head's initial output, one value per regressed DOF.
  PoseNetImpl(ResNetDepth depth, int width, const std::vector<double>& mean_pose);
  torch::Tensor forward(torch::Tensor images);  // [B, 3, H, W] -> [B, outputs]
  int outputs() const { return outputs_; }
  ResNet& backbone() { return backbone_; }

 private:
  ResNet backbone_{nullptr};
  torch::nn::Linear head_{nullptr};
  int outputs_ = 0;
};
TORCH_MODULE(PoseNet);

// Loads a PoseNet run's weights into `net` (built with the run's backbone and width): RUN/
// posenet.pt, or, while the run is still training, the model of RUN/checkpoint.pt. Returns the
// checkpoint's iteration, or -1 for the final model; throws Error naming the run without either.
int LoadPoseNetRunWeights(const std::string& run_dir, PoseNet& net);

// A trained PoseNet run opened for inference: RUN/run.json checked against `character` (Error
// naming the file when it is not a PoseNet run or was trained for another character), the
// network built as it was trained and its weights loaded, in eval mode on the CPU.
struct PoseNetRun {
  PoseNet net{nullptr};
  std::vector<int> regressed;  // RegressedDofs(character.skeleton)
  int input = 0;               // crop size, px
  double crop_margin = 0;
  int checkpoint_iteration = -1;  // LoadPoseNetRunWeights' result
};
PoseNetRun OpenPoseNetRun(const std::string& run_dir, const Skeleton& skeleton);

}  // namespace deepcap
