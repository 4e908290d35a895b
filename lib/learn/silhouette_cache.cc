#include "learn/silhouette_cache.h"

#include <ATen/Parallel.h>

#include <chrono>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/stopwatch.h"

namespace deepcap {

Camera CameraAtScale(const Camera& camera, double scale) {
  if (!(scale > 0 && scale <= 1)) throw Error("silhouette scale: expected a value in (0, 1]");
  Camera scaled = camera;
  scaled.width = std::max(1, static_cast<int>(std::lround(camera.width * scale)));
  scaled.height = std::max(1, static_cast<int>(std::lround(camera.height * scale)));
  scaled.fx = camera.fx * scale;
  scaled.fy = camera.fy * scale;
  scaled.skew = camera.skew * scale;
  scaled.cx = scale * (camera.cx + 0.5) - 0.5;
  scaled.cy = scale * (camera.cy + 0.5) - 0.5;
  return scaled;
}

Rig RigAtScale(const Rig& rig, double scale) {
  Rig scaled = rig;
  for (Camera& camera : scaled.cameras) camera = CameraAtScale(camera, scale);
  return scaled;
}

Eigen::Vector3d DetectionAtScale(const Eigen::Vector3d& detection, double scale) {
  return {scale * (detection.x() + 0.5) - 0.5, scale * (detection.y() + 0.5) - 0.5, detection.z()};
}

cv::Mat MaskAtScale(const cv::Mat& mask, const Camera& scaled_camera) {
  cv::Mat small, binary;
  cv::resize(mask != 0, small, cv::Size(scaled_camera.width, scaled_camera.height), 0, 0,
             cv::INTER_AREA);
  cv::threshold(small, binary, 127, 255, cv::THRESH_BINARY);
  return binary;
}

SilhouetteCache::SilhouetteCache(const Sequence& sequence, const std::vector<int>& frames,
                                 double scale, std::ostream& progress)
    : scale_(scale),
      rig_(RigAtScale(sequence.rig(), scale)),
      frames_(static_cast<int>(frames.size())) {
  const int cameras = rig_.Size();
  const int64_t n = static_cast<int64_t>(frames.size()) * cameras;
  png_.resize(n);
  std::vector<std::string> errors(n);
  const auto start = std::chrono::steady_clock::now();
  const int64_t chunk = 256;
  for (int64_t begin = 0; begin < n; begin += chunk) {
    const int64_t end = std::min(n, begin + chunk);
    at::parallel_for(begin, end, 1, [&](int64_t from, int64_t to) {
      for (int64_t i = from; i < to; ++i) {
        const int camera = static_cast<int>(i % cameras);
        try {
          const cv::Mat mask = sequence.ReadMask(camera, frames[i / cameras]);
          cv::imencode(".png", MaskAtScale(mask, rig_.cameras[camera]), png_[i]);
        } catch (const std::exception& e) {
          errors[i] = e.what();
        }
      }
    });
    for (int64_t i = begin; i < end; ++i)
      if (!errors[i].empty()) throw Error(errors[i]);
    const double elapsed = SecondsSince(start);
    if (end == n || (end / chunk) % 8 == 0)
      progress << "silhouettes: " << end << "/" << n << " masks at scale " << scale << ", ETA "
               << static_cast<int>(elapsed / end * (n - end)) << " s\n";
  }
}

cv::Mat SilhouetteCache::Mask(int frame_index, int camera) const {
  return cv::imdecode(png_[static_cast<size_t>(frame_index) * rig_.Size() + camera],
                      cv::IMREAD_GRAYSCALE);
}

}  // namespace deepcap
