// Images written atomically (a temporary name, renamed on success), so a killed job never leaves
// a half-written frame or mask that a resumed run would take for a finished one.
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

}  // namespace deepcap
