// The contour of a foreground mask as pixel positions, for the data-to-model silhouette term.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace deepcap {

// Foreground pixels of `mask` (CV_8U, non-zero = foreground) with a background 4-neighbour or
// on the image border, as (x, y) pixel centres in row-major order.
std::vector<Eigen::Vector2d> MaskContourPixels(const cv::Mat& mask);

}  // namespace deepcap
