#include "learn/pose_input.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace deepcap {

Camera CropCamera(const Camera& camera, const cv::Matx23d& crop_from_image, int size) {
  const cv::Matx23d& a = crop_from_image;
  if (a(0, 1) != 0 || a(1, 0) != 0 || !(a(0, 0) > 0) || !(a(1, 1) > 0))
    throw Error("CropCamera: expected a crop map of scale and shift only");
  Eigen::Matrix3d affine;
  affine << a(0, 0), 0, a(0, 2), 0, a(1, 1), a(1, 2), 0, 0, 1;
  Camera crop = camera;
  crop.SetK(affine * camera.K());
  crop.width = size;
  crop.height = size;
  return crop;
}

PoseInputRenderer::PoseInputRenderer(const Character& character) : mesh_(character.mesh) {
  if (mesh_.vertices.empty()) throw Error("PoseInputRenderer: expected a template with vertices");
  Eigen::Vector3d lo = mesh_.vertices[0], hi = mesh_.vertices[0];
  for (const Eigen::Vector3d& v : mesh_.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double half = std::max(0.5 * (hi - lo).maxCoeff(), 1e-9);
  for (const Eigen::Vector3d& v : mesh_.vertices)
    normalised_rest_.push_back(((v - centre) / half).cast<float>());
}

const cv::Mat& PoseInputRenderer::Render(const Camera& camera, const cv::Matx23d& crop_from_image,
                                         int size,
                                         const std::vector<Eigen::Vector3d>& vertices_in_world) {
  if (vertices_in_world.size() != mesh_.vertices.size())
    throw Error("PoseInputRenderer: expected one position per template vertex");
  RasterOutputs what;
  what.depth = true;
  rasterizer_.Render(CropCamera(camera, crop_from_image, size), mesh_, vertices_in_world, what,
                     nullptr, &buffers_);
  channels_.create(size, size, CV_32FC4);
  for (int y = 0; y < size; ++y) {
    const int* face = buffers_.triangle_id.ptr<int>(y);
    const cv::Vec3f* weights = buffers_.barycentrics.ptr<cv::Vec3f>(y);
    cv::Vec4f* out = channels_.ptr<cv::Vec4f>(y);
    for (int x = 0; x < size; ++x) {
      if (face[x] < 0) {
        out[x] = cv::Vec4f(0, 0, 0, 0);
        continue;
      }
      const Eigen::Vector3i& f = mesh_.faces[face[x]];
      const Eigen::Vector3f p = weights[x][0] * normalised_rest_[f[0]] +
                                weights[x][1] * normalised_rest_[f[1]] +
                                weights[x][2] * normalised_rest_[f[2]];
      out[x] = cv::Vec4f(1, p.x(), p.y(), p.z());
    }
  }
  return channels_;
}

}  // namespace deepcap
