#include "render/overlay.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace deepcap {

MeshOverlay::MeshOverlay(double opacity, cv::Vec3b bgr) : opacity_(opacity) {
  shading_.ambient = 0.35;
  shading_.diffuse = 0.65;
  shading_.vertex_rgb.assign(1, Eigen::Vector3f(bgr[2] / 255.f, bgr[1] / 255.f, bgr[0] / 255.f));
}

cv::Mat MeshOverlay::Draw(const Camera& camera, const Mesh& mesh,
                          const std::vector<Eigen::Vector3d>& vertices_in_world,
                          const cv::Mat& image) {
  if (image.type() != CV_8UC3 || image.cols != camera.width || image.rows != camera.height)
    throw Error("MeshOverlay: expected a CV_8UC3 image of camera " + camera.name + "'s size");
  if (shading_.vertex_rgb.size() != vertices_in_world.size())
    shading_.vertex_rgb.assign(vertices_in_world.size(), shading_.vertex_rgb.front());
  RasterOutputs what;
  what.colour = true;
  // One colour (shading_ has no texture): the shape is what a viewer judges.
  rasterizer_.Render(camera, mesh, vertices_in_world, what, &shading_, &buffers_);
  cv::Mat blended;
  cv::addWeighted(buffers_.colour, opacity_, image, 1.0 - opacity_, 0.0, blended);
  cv::Mat out = image.clone();
  blended.copyTo(out, buffers_.coverage);
  return out;
}

cv::Mat SideBySide(const std::vector<cv::Mat>& panels, int height) {
  std::vector<cv::Mat> scaled;
  for (const cv::Mat& p : panels) {
    cv::Mat s;
    const int width = std::max(1, static_cast<int>(std::lround(p.cols * double(height) / p.rows)));
    cv::resize(p, s, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    scaled.push_back(s);
  }
  cv::Mat out;
  cv::hconcat(scaled, out);
  return out;
}

FrameSink::FrameSink(const std::string& path, double fps) : destination_(path), fps_(fps) {
  // The writer picks its container by the extension, which TemporaryPathFor keeps.
  if (std::filesystem::path(path).extension() == ".mp4") temporary_ = TemporaryPathFor(path);
}

FrameSink::~FrameSink() {
  if (!closed_ && !temporary_.empty()) std::filesystem::remove(temporary_);
}

void FrameSink::Write(int frame, const cv::Mat& image) {
  namespace fs = std::filesystem;
  // MPEG-4 needs even sides (an odd one is cropped): pad with a black row or column.
  cv::Mat bgr = image;
  if (!temporary_.empty() && (image.cols % 2 || image.rows % 2))
    cv::copyMakeBorder(image, bgr, 0, image.rows % 2, 0, image.cols % 2, cv::BORDER_CONSTANT,
                       cv::Scalar::all(0));
  if (!temporary_.empty() && !writer_.isOpened() && !video_) {
    writer_.open(temporary_, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps_, bgr.size());
    video_ = writer_.isOpened();
    if (!video_) {  // no codec: PNG frames in the folder named like the video
      temporary_.clear();
      destination_ = fs::path(destination_).replace_extension("").string();
    }
  }
  if (video_) {
    writer_.write(bgr);
    ++frames_;
    return;
  }
  bgr = image;  // PNGs keep the exact size
  fs::create_directories(destination_);
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", frame);
  std::vector<uchar> png;
  if (!cv::imencode(".png", bgr, png)) throw Error(destination_ + ": cannot encode a PNG");
  WriteStringAtomically((fs::path(destination_) / name).string(),
                        std::string(png.begin(), png.end()));
}

void FrameSink::Close() {
  if (closed_) return;
  closed_ = true;
  if (!video_) return;
  writer_.release();
  cv::VideoCapture check(temporary_, cv::CAP_FFMPEG);  // as ExtractVideoFrames: no camera probing
  const int frames = check.isOpened() ? static_cast<int>(check.get(cv::CAP_PROP_FRAME_COUNT)) : -1;
  check.release();
  if (frames != frames_) {
    std::filesystem::remove(temporary_);
    throw Error(destination_ + ": cannot write the video (" +
                (frames < 0
                     ? std::string("it does not open")
                     : std::to_string(frames) + " of " + std::to_string(frames_) + " frames") +
                " when read back; is the disk full?)");
  }
  RenameFile(temporary_, destination_);
}

}  // namespace deepcap
