#include "io/video_frames.h"

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress_meter.h"
#include "io/image_file.h"

namespace deepcap {
namespace fs = std::filesystem;

VideoFramesResult ExtractVideoFrames(const std::string& video, const std::string& out_dir,
                                     int first_frame, std::ostream* progress) {
  if (!fs::is_regular_file(video)) throw Error(video + ": expected a video file, file not found");
  // FFmpeg only: CAP_ANY also probes cameras (gphoto2 over USB) for a file name, slowly, and
  // leaks in doing so.
  cv::VideoCapture capture(video, cv::CAP_FFMPEG);
  if (!capture.isOpened()) throw Error(video + ": expected a video OpenCV can decode");
  VideoFramesResult result;
  result.fps = capture.get(cv::CAP_PROP_FPS);
  const long count = static_cast<long>(capture.get(cv::CAP_PROP_FRAME_COUNT));
  std::error_code error;
  fs::create_directories(out_dir, error);
  if (error) throw Error(out_dir + ": cannot create the folder (" + error.message() + ")");
  ProgressMeter meter(progress, fs::path(video).filename().string(), count > 0 ? count : 1,
                      "frames");
  cv::Mat frame;
  const std::vector<int> jpeg = {cv::IMWRITE_JPEG_QUALITY, 95};
  while (capture.read(frame)) {
    if (frame.empty()) break;
    if (result.frames == 0) {
      result.width = frame.cols;
      result.height = frame.rows;
    }
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.jpg", first_frame + result.frames);
    const std::string path = (fs::path(out_dir) / name).string();
    if (!fs::exists(path)) {
      WriteImageAtomically(path, frame, jpeg);
      ++result.written;
    }
    ++result.frames;
    meter.Update(std::min<long>(result.frames, std::max(count, 1L) - 1));
  }
  if (result.frames == 0) throw Error(video + ": expected at least one frame, found none");
  meter.Finish(result.frames);
  return result;
}

}  // namespace deepcap
