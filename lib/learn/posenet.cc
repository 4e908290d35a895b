#include "learn/posenet.h"

#include <torch/nn/init.h>
#include <torch/torch.h>

#include "core/error.h"
#include "io/json_util.h"
#include "learn/training_checkpoint.h"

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
  return LoadRunWeights(run_dir, "posenet.pt", *net);
}

PoseNetRun OpenPoseNetRun(const std::string& run_dir, const Skeleton& skeleton) {
  const std::string path = run_dir + "/run.json";
  const nlohmann::json run = ReadJsonFile(path);
  if (run.value("net", "") != "posenet") throw Error(path + ": expected a posenet run");
  const nlohmann::json& o = run.at("options");
  PoseNetRun opened;
  opened.regressed = RegressedDofs(skeleton);
  if (run.at("regressed_dofs").get<std::vector<int>>() != opened.regressed)
    throw Error(path + ": trained for another character");
  opened.input = o.at("input");
  opened.crop_margin = o.at("crop_margin");
  opened.net = PoseNet(ParseResNetDepth(o.at("backbone")), o.at("width"),
                       std::vector<double>(opened.regressed.size(), 0.0));
  // A run still in training has no posenet.pt yet: its last checkpoint's model serves.
  opened.checkpoint_iteration = LoadPoseNetRunWeights(run_dir, opened.net);
  opened.net->eval();
  return opened;
}

}  // namespace deepcap
