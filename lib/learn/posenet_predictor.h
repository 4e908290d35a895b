// One frame of monocular capture with a trained PoseNet run (the paper's test time): the crop
// around the camera's detections (background removed when a mask is given), PoseNet, the
// translation from the global alignment layer with that one camera's rays, and the template
// skinned (dual quaternions) at the predicted pose. World = W model + t, W = ModelFrameOfCamera.
// This header keeps torch out of its includes.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/rigid_transform.h"
#include "learn/crop.h"
#include "model/camera.h"
#include "model/character.h"

namespace deepcap {

struct MonocularPose {
  Eigen::VectorXd dofs;  // the root rotation relative to the camera (model frame)
  RigidTransformd world_from_model;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // t, mm
  std::vector<Eigen::Vector3d> landmarks_in_world;
  std::vector<Eigen::Vector3d> vertices_in_world;
  cv::Mat crop;      // the network's input (input x input BGR), for DefNet
  CropBox crop_box;  // the crop's box in the camera's image
  double crop_ms = 0, network_ms = 0, alignment_skinning_ms = 0;
};

class PoseNetPredictor {
 public:
  // Loads RUN/run.json and RUN/posenet.pt, or, while the run is still training, the model of
  // RUN/checkpoint.pt (Error naming the file when they do not fit `character`, which must
  // outlive the predictor).
  PoseNetPredictor(const Character& character, const std::string& run_dir,
                   const std::string& device = "cpu");
  ~PoseNetPredictor();

  // The checkpoint's iteration when the model came from one; -1 for the final model.
  int checkpoint_iteration() const { return checkpoint_iteration_; }
  int input() const { return input_; }
  double crop_margin() const { return margin_; }

  // False when no detection of `detections` (per landmark, x px, y px, confidence) is usable.
  bool Predict(const Camera& camera, const cv::Mat& image, const cv::Mat& mask,
               const std::vector<Eigen::Vector3d>& detections, MonocularPose* pose);

  // Predict's three steps, for batches of frames (offline footage): the crop (false when no
  // detection is usable); PoseNet on the poses' crops in one forward pass (their DOFs; each
  // network_ms is the batch's time over its size); the alignment and skinning of one pose.
  bool Crop(const cv::Mat& image, const cv::Mat& mask,
            const std::vector<Eigen::Vector3d>& detections, MonocularPose* pose) const;
  void Regress(const std::vector<MonocularPose*>& poses);
  void Place(const Camera& camera, const std::vector<Eigen::Vector3d>& detections,
             MonocularPose* pose) const;

 private:
  struct Network;
  const Character& character_;
  std::unique_ptr<Network> network_;
  std::vector<int> regressed_;
  int input_ = 0;
  double margin_ = 0;
  int checkpoint_iteration_ = -1;
};

}  // namespace deepcap
