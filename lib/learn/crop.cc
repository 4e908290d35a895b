#include "learn/crop.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace deepcap {

Eigen::Vector2d CropBox::ToCrop(const Eigen::Vector2d& p, int output_size) const {
  // The box's edge x0 maps to the crop's edge, -0.5 in pixel-centre coordinates.
  const double scale = output_size / size;
  return Eigen::Vector2d((p.x() - x0) * scale - 0.5, (p.y() - y0) * scale - 0.5);
}

bool CropAroundDetections(const std::vector<Eigen::Vector3d>& detections, double margin,
                          double min_confidence, CropBox* box) {
  Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const Eigen::Vector3d& d : detections) {
    if (!d.allFinite() || d[2] < min_confidence) continue;
    lo = lo.cwiseMin(d.head<2>());
    hi = hi.cwiseMax(d.head<2>());
  }
  if (!(lo.x() <= hi.x())) return false;
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  const double side = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1.0}) * (1.0 + margin);
  box->size = side;
  box->x0 = centre.x() - 0.5 * side;
  box->y0 = centre.y() - 0.5 * side;
  return true;
}

cv::Matx23d CropFromImage(const CropBox& box, int output_size) {
  // crop = s (image - x0) - 0.5, as CropBox::ToCrop.
  const double s = output_size / box.size;
  return cv::Matx23d(s, 0, -s * box.x0 - 0.5, 0, s, -s * box.y0 - 0.5);
}

cv::Matx23d ComposeAffine(const cv::Matx23d& outer, const cv::Matx23d& inner) {
  const cv::Matx33d a(outer(0, 0), outer(0, 1), outer(0, 2), outer(1, 0), outer(1, 1), outer(1, 2),
                      0, 0, 1);
  const cv::Matx33d b(inner(0, 0), inner(0, 1), inner(0, 2), inner(1, 0), inner(1, 1), inner(1, 2),
                      0, 0, 1);
  const cv::Matx33d c = a * b;
  return cv::Matx23d(c(0, 0), c(0, 1), c(0, 2), c(1, 0), c(1, 1), c(1, 2));
}

cv::Mat CropImage(const cv::Mat& image, const cv::Mat& mask, const CropBox& box, int output_size) {
  if (output_size < 1 || !(box.size > 0)) throw Error("CropImage: expected a positive size");
  if (!mask.empty() && (mask.type() != CV_8U || mask.size() != image.size()))
    throw Error("CropImage: expected a CV_8U mask of the image's size");
  const cv::Matx23d crop_from_image = CropFromImage(box, output_size);
  cv::Mat crop;
  cv::warpAffine(image, crop, crop_from_image, cv::Size(output_size, output_size), cv::INTER_LINEAR,
                 cv::BORDER_CONSTANT, cv::Scalar::all(0));
  if (!mask.empty()) {
    cv::Mat crop_mask;
    cv::warpAffine(mask, crop_mask, crop_from_image, cv::Size(output_size, output_size),
                   cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
    crop.setTo(cv::Scalar::all(0), crop_mask == 0);
  }
  return crop;
}

void JitterColours(const ColourJitter& jitter, std::mt19937* rng, cv::Mat* bgr) {
  if (bgr->type() != CV_8UC3) throw Error("JitterColours: expected a CV_8UC3 image");
  auto factor = [&](double x) {
    return std::uniform_real_distribution<double>(1 - x, 1 + x)(*rng);
  };
  const double brightness = factor(jitter.brightness), contrast = factor(jitter.contrast),
               saturation = factor(jitter.saturation);
  const double hue = std::uniform_real_distribution<double>(-jitter.hue, jitter.hue)(*rng);
  cv::Mat background;
  cv::inRange(*bgr, cv::Scalar::all(0), cv::Scalar::all(0), background);
  cv::Mat f;
  bgr->convertTo(f, CV_32FC3, 1.0 / 255.0);
  f.convertTo(f, -1, brightness);
  cv::Mat grey;
  cv::cvtColor(f, grey, cv::COLOR_BGR2GRAY);
  const double mean = cv::mean(grey, ~background)[0];
  f.convertTo(f, -1, contrast, mean * (1 - contrast));  // (f - mean) contrast + mean
  cv::min(cv::max(f, 0.0), 1.0, f);
  cv::cvtColor(f, grey, cv::COLOR_BGR2GRAY);
  cv::Mat grey3;
  cv::cvtColor(grey, grey3, cv::COLOR_GRAY2BGR);
  cv::addWeighted(f, saturation, grey3, 1 - saturation, 0.0, f);  // grey + (f - grey) s
  cv::min(cv::max(f, 0.0), 1.0, f);
  cv::Mat hsv;
  cv::cvtColor(f, hsv, cv::COLOR_BGR2HSV);  // H in degrees for float images
  std::vector<cv::Mat> channels;
  cv::split(hsv, channels);
  for (int y = 0; y < channels[0].rows; ++y) {
    float* h = channels[0].ptr<float>(y);
    for (int x = 0; x < channels[0].cols; ++x) {
      h[x] = static_cast<float>(std::fmod(h[x] + 360.0 * hue + 360.0, 360.0));
    }
  }
  cv::merge(channels, hsv);
  cv::cvtColor(hsv, f, cv::COLOR_HSV2BGR);
  f.convertTo(*bgr, CV_8UC3, 255.0);
  bgr->setTo(cv::Scalar::all(0), background);
}

void JitterCropGeometry(const CropGeometryJitter& jitter, std::mt19937* rng, cv::Mat* bgr,
                        cv::Matx23d* out_from_in_result) {
  if (bgr->empty() || bgr->rows != bgr->cols) throw Error("JitterCropGeometry: expected a square");
  auto uniform = [&](double x) { return std::uniform_real_distribution<double>(-x, x)(*rng); };
  const double zoom = 1.0 + uniform(jitter.scale);
  const double side = bgr->cols, c = 0.5 * (side - 1);  // the centre, pixel-centre coordinates
  const double dx = uniform(jitter.shift) * side, dy = uniform(jitter.shift) * side;
  const cv::Matx23d out_from_in(zoom, 0, c - zoom * c + dx, 0, zoom, c - zoom * c + dy);
  cv::Mat out;
  cv::warpAffine(*bgr, out, out_from_in, bgr->size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                 cv::Scalar::all(0));
  *bgr = out;
  if (out_from_in_result) *out_from_in_result = out_from_in;
}

cv::Mat AugmentCrop(const cv::Mat& crop, bool colours, const CropGeometryJitter& geometry,
                    std::mt19937* rng, cv::Matx23d* out_from_in) {
  cv::Mat out = crop.clone();
  if (out_from_in) *out_from_in = cv::Matx23d(1, 0, 0, 0, 1, 0);
  if (colours) JitterColours(ColourJitter(), rng, &out);
  if (geometry.scale > 0 || geometry.shift > 0)
    JitterCropGeometry(geometry, rng, &out, out_from_in);
  return out;
}

}  // namespace deepcap
