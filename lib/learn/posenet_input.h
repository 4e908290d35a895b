// The network's input from a crop: BGR bytes -> RGB float [3, H, W] in [0, 1], normalised with
// ImageNet's statistics (so torchvision weights given with --init see what they were trained on).
#pragma once

#include <ATen/core/Tensor.h>
#include <opencv2/core.hpp>

namespace deepcap {

at::Tensor CropToInput(const cv::Mat& bgr);

// A pose-conditioned DefNet's input: the crop's three channels, then those of `pose_channels`
// (CV_32FC4 of the crop's size, learn/pose_input.h) as they are; [7, H, W].
at::Tensor CropAndPoseToInput(const cv::Mat& bgr, const cv::Mat& pose_channels);

}  // namespace deepcap
