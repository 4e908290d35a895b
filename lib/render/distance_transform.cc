#include "render/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace deepcap {

DistanceField::DistanceField(const cv::Mat& mask) {
  if (mask.empty() || mask.type() != CV_8U)
    throw Error("DistanceField: expected a non-empty CV_8U mask");
  width_ = mask.cols;
  height_ = mask.rows;
  const int foreground = cv::countNonZero(mask);
  if (foreground == 0 || foreground == static_cast<int>(mask.total())) {
    // No contour: a constant beyond any distance in the image, of the right sign.
    const float far = static_cast<float>(width_ + height_);
    constant_ = foreground == 0 ? far : -far;
    return;
  }
  const cv::Rect box = cv::boundingRect(mask);
  roi_ = cv::Rect(box.x - kMargin, box.y - kMargin, box.width + 2 * kMargin,
                  box.height + 2 * kMargin) &
         cv::Rect(0, 0, width_, height_);
  // distanceTransform gives, for each non-zero pixel, the distance to the nearest zero pixel.
  cv::Mat inside_mask, background, inside, outside;
  cv::compare(mask(roi_), 0, inside_mask, cv::CMP_NE);  // 255 = foreground
  cv::bitwise_not(inside_mask, background);
  cv::distanceTransform(inside_mask, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::distanceTransform(background, outside, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  // Both are >= 1 where defined; subtracting 0.5 puts the zero half-way between the last
  // foreground pixel and the first background pixel.
  distance_.create(roi_.size(), CV_32F);
  for (int y = 0; y < roi_.height; ++y) {
    const uchar* m = inside_mask.ptr<uchar>(y);
    const float* in = inside.ptr<float>(y);
    const float* out = outside.ptr<float>(y);
    float* d = distance_.ptr<float>(y);
    for (int x = 0; x < roi_.width; ++x) d[x] = m[x] ? 0.5f - in[x] : out[x] - 0.5f;
  }
  // Contour pixels: foreground with a background 4-neighbour inside the image.
  for (int y = 0; y < roi_.height; ++y) {
    const uchar* m = inside_mask.ptr<uchar>(y);
    const uchar* up = y > 0 ? inside_mask.ptr<uchar>(y - 1) : nullptr;
    const uchar* down = y + 1 < roi_.height ? inside_mask.ptr<uchar>(y + 1) : nullptr;
    for (int x = 0; x < roi_.width; ++x) {
      if (!m[x]) continue;
      if ((x > 0 && !m[x - 1]) || (x + 1 < roi_.width && !m[x + 1]) || (up && !up[x]) ||
          (down && !down[x]))
        contour_.emplace_back(roi_.x + x, roi_.y + y);
    }
  }
}

float DistanceField::Outside(int x, int y) const {
  if (contour_.empty()) return constant_;
  // Every foreground pixel lies inside roi_, so (x, y) is background: its distance to the
  // nearest foreground pixel, which is a contour pixel. Integer squared distances, then the
  // float square root as distanceTransform takes it.
  int64_t best = std::numeric_limits<int64_t>::max();
  for (const cv::Point& c : contour_) {
    const int64_t dx = c.x - x, dy = c.y - y;
    best = std::min(best, dx * dx + dy * dy);
  }
  return std::sqrt(static_cast<float>(best)) - 0.5f;
}

cv::Mat DistanceField::Dense() const {
  cv::Mat dense(height_, width_, CV_32F);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) dense.at<float>(y, x) = At(x, y);
  return dense;
}

double DistanceField::ValueAndGradient(const Eigen::Vector2d& pixel,
                                       Eigen::Vector2d* gradient) const {
  if (width_ == 0) throw Error("DistanceField: empty field");
  const int w = width_, h = height_;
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
  double d00, d10, d01, d11;
  if (roi_.contains(cv::Point(x0, y0)) && roi_.contains(cv::Point(x1, y1))) {
    const float* row0 = distance_.ptr<float>(y0 - roi_.y) - roi_.x;
    const float* row1 = distance_.ptr<float>(y1 - roi_.y) - roi_.x;
    d00 = row0[x0], d10 = row0[x1], d01 = row1[x0], d11 = row1[x1];
  } else {
    d00 = At(x0, y0), d10 = At(x1, y0), d01 = At(x0, y1), d11 = At(x1, y1);
  }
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
  if (width_ == 0) throw Error("DistanceField: empty field");
  // Nearest pixel, clamped to the image (NaN goes to 0).
  const double px = std::floor(pixel[0] + 0.5), py = std::floor(pixel[1] + 0.5);
  const int x = px > 0 ? static_cast<int>(std::min(px, width_ - 1.0)) : 0;
  const int y = py > 0 ? static_cast<int>(std::min(py, height_ - 1.0)) : 0;
  // 3 x 3 Sobel, the border replicated.
  const int xm = std::max(x - 1, 0), xp = std::min(x + 1, width_ - 1);
  const int ym = std::max(y - 1, 0), yp = std::min(y + 1, height_ - 1);
  const float gx =
      (At(xp, ym) + 2 * At(xp, y) + At(xp, yp)) - (At(xm, ym) + 2 * At(xm, y) + At(xm, yp));
  const float gy =
      (At(xm, yp) + 2 * At(x, yp) + At(xp, yp)) - (At(xm, ym) + 2 * At(x, ym) + At(xp, ym));
  const Eigen::Vector2d g(gx, gy);
  const double norm = g.norm();
  return norm > 0 ? Eigen::Vector2d(g / norm) : Eigen::Vector2d::Zero();
}

bool DistanceField::IsForeground(const Eigen::Vector2d& pixel) const {
  const double fx = std::floor(pixel[0] + 0.5), fy = std::floor(pixel[1] + 0.5);
  if (!(fx >= 0 && fx < width_ && fy >= 0 && fy < height_)) return false;
  // Foreground pixels hold <= -0.5, background ones >= 0.5.
  return At(static_cast<int>(fx), static_cast<int>(fy)) < 0;
}

}  // namespace deepcap
