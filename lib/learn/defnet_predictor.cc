#include "learn/defnet_predictor.h"

#include <torch/torch.h>

#include <chrono>
#include <filesystem>

#include "core/error.h"
#include "core/stopwatch.h"
#include "io/graph_io.h"
#include "io/json_util.h"
#include "layers/posed_surface.h"
#include "learn/defnet.h"
#include "learn/node_input.h"
#include "learn/posenet_input.h"
#include "learn/training_checkpoint.h"

namespace deepcap {

struct DefNetPredictor::Network {
  DefNet net{nullptr};
  torch::Device device{torch::kCPU};
};

DefNetPredictor::DefNetPredictor(const Character& character, const std::string& run_dir,
                                 const std::string& device)
    : character_(character), network_(std::make_unique<Network>()) {
  const std::string path = run_dir + "/run.json";
  const nlohmann::json run = ReadJsonFile(path);
  if (run.value("net", "") != "defnet") throw Error(path + ": expected a defnet run");
  namespace fs = std::filesystem;
  graph_ = ReadEmbeddedGraphFor(run_dir + "/graph.json", character);
  if (run.at("num_nodes") != graph_.NumNodes())
    throw Error(run_dir + "/graph.json: expected " + run.at("num_nodes").dump() + " nodes");
  input_ = run.at("input");
  margin_ = run.at("crop_margin");
  pose_channels_ = run.value("pose_channels", 0);
  if (pose_channels_ != 0 && pose_channels_ != kPoseInputChannels)
    throw Error(path + ": expected pose_channels 0 or " + std::to_string(kPoseInputChannels));
  if (pose_channels_ > 0) renderer_ = std::make_unique<PoseInputRenderer>(character);
  const std::string head = run.value("head", "global");
  if (head != "global" && head != "nodes")
    throw Error(path + ": expected head \"global\" or \"nodes\", found \"" + head + "\"");
  node_head_ = head == "nodes";
  network_->net = DefNet(ParseResNetDepth(run.at("backbone")), run.at("width"), graph_.NumNodes(),
                         pose_channels_, node_head_);
  checkpoint_iteration_ = LoadRunWeights(run_dir, "defnet.pt", *network_->net);
  network_->device = torch::Device(device);
  network_->net->to(network_->device);
  network_->net->eval();
  layer_ = std::make_unique<DeformationLayer>(character, graph_);
}

DefNetPredictor::~DefNetPredictor() = default;

double DefNetPredictor::Deform(const Camera& camera, MonocularPose* pose,
                               std::vector<double>* node_euler,
                               std::vector<double>* node_translation) {
  std::vector<std::vector<double>> eulers, translations;
  const double ms = DeformAll(camera, {pose}, &eulers, &translations);
  *node_euler = std::move(eulers[0]);
  *node_translation = std::move(translations[0]);
  return ms;
}

double DefNetPredictor::DeformAll(const Camera& camera, const std::vector<MonocularPose*>& poses,
                                  std::vector<std::vector<double>>* node_euler,
                                  std::vector<std::vector<double>>* node_translation) {
  node_euler->assign(poses.size(), {});
  node_translation->assign(poses.size(), {});
  if (poses.empty()) return 0;
  const auto start = std::chrono::steady_clock::now();
  torch::Tensor out;
  {
    torch::NoGradGuard no_grad;
    std::vector<torch::Tensor> inputs;
    const int nodes = graph_.NumNodes();
    std::vector<float> node_inputs(node_head_ ? poses.size() * nodes * kNodeInputValues : 0);
    for (size_t p = 0; p < poses.size() && node_head_; ++p)
      ComputeNodeInputs(graph_, poses[p]->vertices_in_world, camera,
                        CropFromImage(poses[p]->crop_box, input_), input_,
                        node_inputs.data() + p * nodes * kNodeInputValues);
    for (const MonocularPose* pose : poses) {
      if (!renderer_) {
        inputs.push_back(CropToInput(pose->crop));
        continue;
      }
      const cv::Mat& channels = renderer_->Render(camera, CropFromImage(pose->crop_box, input_),
                                                  input_, pose->vertices_in_world);
      inputs.push_back(CropAndPoseToInput(pose->crop, channels));  // a copy
    }
    torch::Tensor node_tensor;
    if (node_head_)
      node_tensor = torch::from_blob(node_inputs.data(),
                                     {static_cast<int64_t>(poses.size()), nodes, kNodeInputValues})
                        .to(network_->device);
    out = network_->net->forward(torch::stack(inputs).to(network_->device), node_tensor)
              .to(torch::kCPU, torch::kDouble)
              .contiguous();
  }
  const int n = 3 * graph_.NumNodes();
  for (size_t p = 0; p < poses.size(); ++p) {
    const double* v = out.data_ptr<double>() + p * 2 * n;
    (*node_euler)[p].assign(v, v + n);
    (*node_translation)[p].assign(v + n, v + 2 * n);
    MonocularPose& pose = *poses[p];
    pose.vertices_in_world =
        PosedSurface(character_, layer_.get(), pose.dofs, Eigen::Vector3d::Zero(), (*node_euler)[p],
                     (*node_translation)[p]);
    for (Eigen::Vector3d& x : pose.vertices_in_world)
      x = pose.world_from_model * x + pose.translation;
  }
  return MillisecondsSince(start) / static_cast<double>(poses.size());
}

}  // namespace deepcap
