// PoseNet's and DefNet's input (Sec. 3.2): a square crop of one camera's image around that
// camera's 2D detections, with a margin, resized to the network's input size, the background
// removed with the sequence's mask, and the paper's colour augmentation. Pixels, OpenCV's
// convention (pixel (0, 0) is the centre of the top-left pixel).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

namespace deepcap {

// The square [x0, x0 + size] x [y0, y0 + size] in image pixel coordinates (pixel centres at
// integers: a box from -0.5 to W - 0.5 spans a whole image row).
struct CropBox {
  double x0 = 0, y0 = 0, size = 0;
  // The crop pixel (of an output of `output_size` px) that image pixel p maps to.
  Eigen::Vector2d ToCrop(const Eigen::Vector2d& p, int output_size) const;
};

// The smallest square centred on the detections' bounding box that holds it, enlarged by
// `margin` (0.2: 20 % more side). Detections below `min_confidence` or not finite are ignored.
// False when no detection is usable.
bool CropAroundDetections(const std::vector<Eigen::Vector3d>& detections, double margin,
                          double min_confidence, CropBox* box);

// The box resampled to output_size x output_size (bilinear; outside the image is black). With a
// mask (CV_8U, the image's size), pixels whose mask is 0 are black: the background removed.
cv::Mat CropImage(const cv::Mat& image, const cv::Mat& mask, const CropBox& box, int output_size);

// The paper's augmentation: brightness, contrast and saturation factors drawn uniformly from
// [1 - x, 1 + x] and a hue shift from [-hue, hue] (in turns of the colour wheel), as torchvision's
// ColorJitter; black (background) pixels stay black.
struct ColourJitter {
  double brightness = 0.4, contrast = 0.4, saturation = 0.4, hue = 0.1;
};
void JitterColours(const ColourJitter& jitter, std::mt19937* rng, cv::Mat* bgr);

// Geometric augmentation of a crop, as if its box had been drawn from noisier detections: a zoom
// about the crop's centre by a factor from [1 - scale, 1 + scale] and a shift of each axis by a
// fraction of the side from [-shift, shift]; what comes in from outside is black (background).
// Only the input changes: the losses see every camera's detections, not the crop, so the labels
// stay exact.
struct CropGeometryJitter {
  double scale = 0.1, shift = 0.05;
};
// `out_from_in`, when not null, receives the jitter's affine map of crop pixels.
void JitterCropGeometry(const CropGeometryJitter& jitter, std::mt19937* rng, cv::Mat* bgr,
                        cv::Matx23d* out_from_in = nullptr);

// The affine map from image pixels to the pixels of the box's crop (CropBox::ToCrop).
cv::Matx23d CropFromImage(const CropBox& box, int output_size);

// The affine map `outer` after `inner` (outer(inner(p))).
cv::Matx23d ComposeAffine(const cv::Matx23d& outer, const cv::Matx23d& inner);

// A training sample's input from a cached crop: a copy, colour-jittered when `colours`, then
// geometrically jittered unless both ranges are 0, both drawn from `rng` in that order.
// `out_from_in`, when not null, receives the geometric jitter (the identity without one).
cv::Mat AugmentCrop(const cv::Mat& crop, bool colours, const CropGeometryJitter& geometry,
                    std::mt19937* rng, cv::Matx23d* out_from_in = nullptr);

}  // namespace deepcap
