#include "render/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace deepcap {

DistanceField::DistanceField(const cv::Mat& mask) {
  if (mask.empty() || mask.type() != CV_8U)
    throw Error("DistanceField: expected a non-empty CV_8U mask");
  cv::compare(mask, 0, mask_, cv::CMP_NE);  // 255 = foreground
  const int foreground = cv::countNonZero(mask_);
  const int total = static_cast<int>(mask_.total());
  if (foreground == 0 || foreground == total) {
    // No contour: a constant beyond any distance in the image, of the right sign.
    const float far = static_cast<float>(mask_.cols + mask_.rows);
    distance_.create(mask_.size(), CV_32F);
    distance_.setTo(foreground == 0 ? far : -far);
  } else {
    // distanceTransform gives, for each non-zero pixel, the distance to the nearest zero pixel.
    cv::Mat inside, outside, background;
    cv::bitwise_not(mask_, background);
    cv::distanceTransform(mask_, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    cv::distanceTransform(background, outside, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    // Both are >= 1 where defined; subtracting 0.5 puts the zero half-way between the last
    // foreground pixel and the first background pixel.
    distance_.create(mask_.size(), CV_32F);
    for (int y = 0; y < mask_.rows; ++y) {
      const uchar* m = mask_.ptr<uchar>(y);
      const float* in = inside.ptr<float>(y);
      const float* out = outside.ptr<float>(y);
      float* d = distance_.ptr<float>(y);
      for (int x = 0; x < mask_.cols; ++x) d[x] = m[x] ? 0.5f - in[x] : out[x] - 0.5f;
    }
  }
  cv::Sobel(distance_, sobel_x_, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(distance_, sobel_y_, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
}

double DistanceField::ValueAndGradient(const Eigen::Vector2d& pixel,
                                       Eigen::Vector2d* gradient) const {
  if (distance_.empty()) throw Error("DistanceField: empty field");
  const int w = distance_.cols, h = distance_.rows;
  // Clamped to the border: there the interpolant is constant across, so that derivative is 0.
  double x = pixel[0], y = pixel[1];
  bool clamped_x = false, clamped_y = false;
  if (!(x > 0)) x = 0, clamped_x = true;  // NaN clamps too
  if (x > w - 1) x = w - 1, clamped_x = true;
  if (!(y > 0)) y = 0, clamped_y = true;
  if (y > h - 1) y = h - 1, clamped_y = true;
  const int x0 = std::min(static_cast<int>(x), std::max(w - 2, 0));
  const int y0 = std::min(static_cast<int>(y), std::max(h - 2, 0));
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const double fx = x - x0, fy = y - y0;
  const double d00 = distance_.at<float>(y0, x0), d10 = distance_.at<float>(y0, x1);
  const double d01 = distance_.at<float>(y1, x0), d11 = distance_.at<float>(y1, x1);
  if (gradient != nullptr) {
    (*gradient)[0] = clamped_x ? 0.0 : (1 - fy) * (d10 - d00) + fy * (d11 - d01);
    (*gradient)[1] = clamped_y ? 0.0 : (1 - fx) * (d01 - d00) + fx * (d11 - d10);
  }
  return (1 - fy) * ((1 - fx) * d00 + fx * d10) + fy * ((1 - fx) * d01 + fx * d11);
}

double DistanceField::Value(const Eigen::Vector2d& pixel) const {
  return ValueAndGradient(pixel, nullptr);
}

Eigen::Vector2d DistanceField::OutwardNormal(const Eigen::Vector2d& pixel) const {
  if (distance_.empty()) throw Error("DistanceField: empty field");
  // Nearest pixel, clamped to the image (NaN goes to 0).
  const double px = std::floor(pixel[0] + 0.5), py = std::floor(pixel[1] + 0.5);
  const int x = px > 0 ? static_cast<int>(std::min(px, distance_.cols - 1.0)) : 0;
  const int y = py > 0 ? static_cast<int>(std::min(py, distance_.rows - 1.0)) : 0;
  const Eigen::Vector2d g(sobel_x_.at<float>(y, x), sobel_y_.at<float>(y, x));
  const double norm = g.norm();
  return norm > 0 ? Eigen::Vector2d(g / norm) : Eigen::Vector2d::Zero();
}

bool DistanceField::IsForeground(const Eigen::Vector2d& pixel) const {
  const double fx = std::floor(pixel[0] + 0.5), fy = std::floor(pixel[1] + 0.5);
  if (!(fx >= 0 && fx < mask_.cols && fy >= 0 && fy < mask_.rows)) return false;
  return mask_.at<uchar>(static_cast<int>(fy), static_cast<int>(fx)) != 0;
}

}  // namespace deepcap
