// A pose-conditioned DefNet's extra input (`train --net=defnet --pose_input`): the undeformed
// template at the pose DefNet's output will deform, rendered into the crop the network sees.
// Per crop pixel, four channels: coverage (1 where the posed template covers the pixel, else 0)
// and the rest-frame position of the surface point seen there, normalised to [-1, 1] by the
// rest template's bounding box (its centre at 0; 0 where empty). DefNet's A and T live in the
// rest frame, so these channels tell it which part of the template PoseNet put where, and the
// image shows where that part really is: a local alignment the network can learn on training
// frames and apply to poses it has not seen. This header keeps torch out of its includes.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "model/camera.h"
#include "model/character.h"
#include "render/rasterizer.h"

namespace deepcap {

constexpr int kPoseInputChannels = 4;

class PoseInputRenderer final {
 public:
  explicit PoseInputRenderer(const Character& character);

  // The channels (CV_32FC4, size x size) of the template's vertices `vertices_in_world` seen by
  // `camera` (distortion included), mapped into the crop by `crop_from_image` (image pixels to
  // crop pixels: CropFromImage, then any geometric jitter; scale and shift only). Buffers are
  // reused between calls; one renderer per thread.
  const cv::Mat& Render(const Camera& camera, const cv::Matx23d& crop_from_image, int size,
                        const std::vector<Eigen::Vector3d>& vertices_in_world);
  // The last Render's channels.
  const cv::Mat& channels() const { return channels_; }

 private:
  const Mesh& mesh_;
  std::vector<Eigen::Vector3f> normalised_rest_;  // per vertex
  Rasterizer rasterizer_;
  RasterBuffers buffers_;
  cv::Mat channels_;
};

// `camera` seen through the crop: the same rays, intrinsics K' = A K for the affine A (scale and
// shift only; Error otherwise), width and height `size`.
Camera CropCamera(const Camera& camera, const cv::Matx23d& crop_from_image, int size);

}  // namespace deepcap
