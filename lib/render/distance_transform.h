// Signed distance transform of a foreground mask (OpenCV distanceTransform, exact L2), with
// bilinear look-up of its value and gradient. Positive outside the foreground, negative inside,
// so a model boundary vertex is pulled to the mask contour. The contour lies half-way between
// pixels: a background pixel holds (distance to the nearest foreground pixel) - 0.5 and a
// foreground pixel -((distance to the nearest background pixel) - 0.5), so 4-neighbours across
// the contour hold +0.5 and -0.5 and the bilinear value is 0 at their midpoint. A mask without
// contour (all background / all foreground) gives the constant +(w + h) / -(w + h).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace deepcap {

class DistanceField {
 public:
  DistanceField() = default;
  // `mask`: CV_8U, non-zero = foreground. Throws Error for another type or an empty mask.
  explicit DistanceField(const cv::Mat& mask);

  int width() const { return distance_.cols; }
  int height() const { return distance_.rows; }
  const cv::Mat& distance() const { return distance_; }  // CV_32F signed distance, px

  // Bilinear value at a pixel position (clamped to the image border) and its exact gradient
  // (the derivative of the bilinear interpolant, so value and gradient are consistent).
  double Value(const Eigen::Vector2d& pixel) const;
  double ValueAndGradient(const Eigen::Vector2d& pixel, Eigen::Vector2d* gradient) const;
  // Sobel gradient of the distance at the nearest pixel: the outward image normal used by the
  // directional weight.
  Eigen::Vector2d OutwardNormal(const Eigen::Vector2d& pixel) const;
  // Mask at the nearest pixel; false outside the image.
  bool IsForeground(const Eigen::Vector2d& pixel) const;

 private:
  cv::Mat distance_;
  cv::Mat sobel_x_, sobel_y_;
  cv::Mat mask_;
};

}  // namespace deepcap
