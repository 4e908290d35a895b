// Pictures of results people can look at (the paper's figures): a mesh shaded over a camera's
// image, panels side by side, and a frame sink that writes an MP4 or, without a codec, PNGs.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "model/camera.h"
#include "model/mesh.h"
#include "render/rasterizer.h"

namespace deepcap {

// `image` (the camera's, CV_8UC3) with the mesh (faces of `mesh`, `vertices_in_world`) Lambert-
// shaded in a single colour, lit from the camera, blended in at `opacity` where it covers a
// pixel; uncovered pixels keep the image's.
class MeshOverlay {
 public:
  explicit MeshOverlay(double opacity = 0.75, cv::Vec3b bgr = cv::Vec3b(230, 190, 120));
  cv::Mat Draw(const Camera& camera, const Mesh& mesh,
               const std::vector<Eigen::Vector3d>& vertices_in_world, const cv::Mat& image);

 private:
  double opacity_;
  Shading shading_;
  Rasterizer rasterizer_;
  RasterBuffers buffers_;
};

// The panels scaled to `height` px (keeping their aspect) and placed left to right.
cv::Mat SideBySide(const std::vector<cv::Mat>& panels, int height);

// Frames to FILE.mp4 (OpenCV's writer, mp4v; odd sides padded to even with black) or to a folder of
// <frame:06d>.png. An .mp4 path whose codec cannot be opened falls back to PNGs in the folder of
// that name without ".mp4"; the video is written under a temporary name and renamed by Close, so a
// killed run leaves no half-written file at `path`. Close reads the video back (OpenCV's writer
// reports no failing write): one that does not open with every frame (a full disk) is an Error
// "PATH: cannot write the video ..." and is removed.
class FrameSink {
 public:
  FrameSink(const std::string& path, double fps);
  ~FrameSink();
  void Write(int frame, const cv::Mat& image);  // CV_8UC3
  void Close();
  // Where the frames went (the .mp4 or the folder) and whether as a video.
  const std::string& destination() const { return destination_; }
  bool video() const { return video_; }

 private:
  std::string destination_, temporary_;
  double fps_;
  bool video_ = false, closed_ = false;
  int frames_ = 0;  // written to the video
  cv::VideoWriter writer_;
};

}  // namespace deepcap
