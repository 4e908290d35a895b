#include "learn/posenet.h"

#include <torch/nn/init.h>
#include <torch/torch.h>

#include <filesystem>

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

int LoadPoseNetRunWeights(const std::string& run_dir, PoseNet& net) {
  const std::string final_model = run_dir + "/posenet.pt", checkpoint = run_dir + "/checkpoint.pt";
  if (std::filesystem::exists(final_model)) {
    torch::load(net, final_model);
    return -1;
  }
  if (!std::filesystem::exists(checkpoint))
    throw Error(run_dir + ": expected posenet.pt or checkpoint.pt (a trained PoseNet run)");
  torch::serialize::InputArchive archive, model;
  archive.load_from(checkpoint);
  archive.read("model", model);
  net->load(model);
  c10::IValue iteration;
  archive.read("iteration", iteration);
  return static_cast<int>(iteration.toInt());
}

}  // namespace deepcap
