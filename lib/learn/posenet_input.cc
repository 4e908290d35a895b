#include "learn/posenet_input.h"

#include <torch/torch.h>

#include "core/error.h"

namespace deepcap {

at::Tensor CropToInput(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || !bgr.isContinuous())
    throw Error("CropToInput: expected a continuous CV_8UC3 image");
  const torch::Tensor t = torch::from_blob(bgr.data, {bgr.rows, bgr.cols, 3}, torch::kUInt8)
                              .flip(2)
                              .permute({2, 0, 1})
                              .to(torch::kFloat)
                              .div(255.0);
  const torch::Tensor mean = torch::tensor({0.485, 0.456, 0.406}).view({3, 1, 1});
  const torch::Tensor std = torch::tensor({0.229, 0.224, 0.225}).view({3, 1, 1});
  return (t - mean) / std;
}

at::Tensor CropAndPoseToInput(const cv::Mat& bgr, const cv::Mat& pose_channels) {
  if (pose_channels.type() != CV_32FC4 || !pose_channels.isContinuous() ||
      pose_channels.size() != bgr.size())
    throw Error("CropAndPoseToInput: expected continuous CV_32FC4 channels of the crop's size");
  const torch::Tensor pose =
      torch::from_blob(pose_channels.data, {bgr.rows, bgr.cols, 4}, torch::kFloat)
          .permute({2, 0, 1});
  return torch::cat({CropToInput(bgr), pose}, 0);
}

}  // namespace deepcap
