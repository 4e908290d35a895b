// Signed distance transform of a foreground mask (OpenCV distanceTransform, exact L2), with
// bilinear look-up of its value and gradient. Positive outside the foreground, negative inside,
// so a model boundary vertex is pulled to the mask contour. The contour lies half-way between
// pixels: a background pixel holds (distance to the nearest foreground pixel) - 0.5 and a
// foreground pixel -((distance to the nearest background pixel) - 0.5), so 4-neighbours across
// the contour hold +0.5 and -0.5 and the bilinear value is 0 at their midpoint. A mask without
// contour (all background / all foreground) gives the constant +(w + h) / -(w + h).
// Only the mask's bounding box grown by kMargin px is transformed (OpenCV's exact L2 on that
// region: every foreground pixel and its nearest background pixel lie inside it); a pixel
// outside it is at the distance to the nearest contour pixel (a foreground pixel with a
// background 4-neighbour, which the nearest foreground pixel always is), found by search. The
// field equals the whole image's transform at every pixel, at a fraction of its time and memory
// (a studio mask covers ~10% of the image).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace deepcap {

class DistanceField {
 public:
  DistanceField() = default;
  // `mask`: CV_8U, non-zero = foreground. Throws Error for another type or an empty mask.
  explicit DistanceField(const cv::Mat& mask);

  static constexpr int kMargin = 32;

  int width() const { return width_; }
  int height() const { return height_; }
  // Signed distance at pixel (x, y) inside the image, px.
  float At(int x, int y) const {
    return roi_.contains(cv::Point(x, y)) ? distance_.ptr<float>(y - roi_.y)[x - roi_.x]
                                          : Outside(x, y);
  }
  // The whole field as a CV_32F image (At at every pixel; for tests and inspection).
  cv::Mat Dense() const;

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
  float Outside(int x, int y) const;  // At, for a pixel outside roi_

  int width_ = 0, height_ = 0;
  cv::Rect roi_;                    // where distance_ holds the field
  cv::Mat distance_;                // CV_32F, roi_'s size
  float constant_ = 0;              // the field of a mask without contour (roi_ empty)
  std::vector<cv::Point> contour_;  // contour pixels, image coordinates
};

}  // namespace deepcap
