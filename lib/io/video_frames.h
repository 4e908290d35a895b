// Frames of a video file (any container and codec OpenCV's videoio reads: FFmpeg on Debian), for
// footage recorded as one video per camera.
#pragma once

#include <ostream>
#include <string>

namespace deepcap {

struct VideoFramesResult {
  int frames = 0;    // frames decoded
  int written = 0;   // JPEGs written (existing ones are kept: a rerun resumes)
  double fps = 0.0;  // the container's frame rate (0 when it does not say)
  int width = 0, height = 0;
};

// Decodes `video` and writes frame i (0-based) as `out_dir`/<first_frame + i:06d>.jpg (JPEG quality
// 95), each atomically, with progress on `progress` (may be null). Throws Error naming the file
// when it cannot be opened or holds no frame.
VideoFramesResult ExtractVideoFrames(const std::string& video, const std::string& out_dir,
                                     int first_frame = 0, std::ostream* progress = nullptr);

}  // namespace deepcap
