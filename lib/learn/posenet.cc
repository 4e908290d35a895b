#include "learn/posenet.h"

#include <torch/nn/init.h>
#include <torch/torch.h>

#include "core/error.h"

namespace deepcap {

std::vector<int> RegressedDofs(const Skeleton& skeleton) {
  std::vector<int> dofs;
  for (int d = 0; d < skeleton.NumDofs(); ++d) {
    bool prismatic = false;
    for (const DofJoint& dj : skeleton.dofs[d].joints)
      prismatic |= skeleton.joints[dj.joint].type == JointType::kPrismatic && dj.weight != 0.0;
    if (!prismatic) dofs.push_back(d);
  }
  return dofs;
}

PoseNetImpl::PoseNetImpl(ResNetDepth depth, int width, const std::vector<double>& mean_pose)
    : outputs_(static_cast<int>(mean_pose.size())) {
  if (mean_pose.empty()) throw Error("PoseNet: expected at least one output");
  backbone_ = register_module("backbone", ResNet(depth, width));
  head_ = register_module("head", torch::nn::Linear(backbone_->features(), outputs_));
  torch::NoGradGuard no_grad;
  torch::nn::init::normal_(head_->weight, 0.0, 1e-3);
  head_->bias.copy_(torch::tensor(mean_pose, torch::kDouble).to(head_->bias.dtype()));
}

torch::Tensor PoseNetImpl::forward(torch::Tensor images) { return head_(backbone_(images)); }

}  // namespace deepcap
