// Images written atomically (a temporary name, renamed on success), so a killed job never leaves
// a half-written frame or mask that a resumed run would take for a finished one; and read with
// errors that name the file.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace deepcap {

// Encodes `image` in the format its extension names, writes it to a temporary name next to
// `path` and renames it. Throws Error "PATH: cannot write the image ..." or "PATH: cannot write
// the file (REASON)" (a full disk) and leaves nothing behind.
void WriteImageAtomically(const std::string& path, const cv::Mat& image,
                          const std::vector<int>& params = {});

// cv::imread(path, flags) that names the file: throws Error "PATH: expected WHAT OpenCV can read"
// when OpenCV reads nothing, and "PATH: expected WHAT OpenCV can read, found an error: ..." when
// it throws (a header that claims a huge image fails OpenCV's size check with a cv::Exception
// that names no file).
cv::Mat ReadImageFile(const std::string& path, int flags, const std::string& what = "an image");

}  // namespace deepcap
