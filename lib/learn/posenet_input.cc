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

}  // namespace deepcap
