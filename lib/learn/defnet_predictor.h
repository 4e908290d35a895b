// DefNet at test time: a trained DefNet run (learn/defnet_training.h) opened with its embedded
// graph, regressing the graph's A and T from the crop PoseNet saw (MonocularPose::crop), and the
// deformed template posed as the paper's Eq. 10: world = W (deformation layer at PoseNet's DOFs
// with A, T) + t. A pose-conditioned DefNet (learn/pose_input.h) also sees PoseNet's posed
// template rendered into the crop; a node head (learn/node_input.h), where PoseNet's pose puts
// each node in it. This header keeps torch out of its includes.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "layers/deformation_layer.h"
#include "learn/pose_input.h"
#include "learn/posenet_predictor.h"
#include "model/character.h"
#include "model/embedded_graph.h"

namespace deepcap {

class DefNetPredictor {
 public:
  // Loads RUN_D/run.json, graph.json and defnet.pt (or, while training, its checkpoint's model);
  // Error naming the file when it is not a DefNet run or was trained for another character.
  DefNetPredictor(const Character& character, const std::string& run_dir,
                  const std::string& device = "cpu");
  ~DefNetPredictor();

  int checkpoint_iteration() const { return checkpoint_iteration_; }
  int input() const { return input_; }
  double crop_margin() const { return margin_; }
  const EmbeddedGraph& graph() const { return graph_; }
  int pose_channels() const { return pose_channels_; }
  bool node_head() const { return node_head_; }

  // Predicts A, T from pose->crop (and, pose-conditioned, pose->vertices_in_world, the posed
  // template, seen by `camera` through pose->crop_box) and replaces pose->vertices_in_world by the
  // deformed surface; returns the milliseconds taken (network and deformation layer).
  double Deform(const Camera& camera, MonocularPose* pose, std::vector<double>* node_euler,
                std::vector<double>* node_translation);
  // Deform for several poses with one forward pass; A, T per pose; returns the milliseconds per
  // pose.
  double DeformAll(const Camera& camera, const std::vector<MonocularPose*>& poses,
                   std::vector<std::vector<double>>* node_euler,
                   std::vector<std::vector<double>>* node_translation);

 private:
  struct Network;
  const Character& character_;
  EmbeddedGraph graph_;
  std::unique_ptr<DeformationLayer> layer_;
  std::unique_ptr<Network> network_;
  std::unique_ptr<PoseInputRenderer> renderer_;
  int pose_channels_ = 0;
  bool node_head_ = false;  // run.json's "head": "nodes"
  int input_ = 0;
  double margin_ = 0;
  int checkpoint_iteration_ = -1;
};

}  // namespace deepcap
