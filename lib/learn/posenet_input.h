// The network's input from a crop: BGR bytes -> RGB float [3, H, W] in [0, 1], normalised with
// ImageNet's statistics (so torchvision weights given with --init see what they were trained on).
#pragma once

#include <ATen/core/Tensor.h>
#include <opencv2/core.hpp>

namespace deepcap {

at::Tensor CropToInput(const cv::Mat& bgr);

}  // namespace deepcap
