// Images written atomically (a temporary name, renamed on success), so a killed job never leaves
// a half-written frame or mask that a resumed run would take for a finished one.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace deepcap {

// cv::imwrite to a temporary name next to `path` (keeping its extension, which picks the
// format), then a rename. Throws Error "PATH: cannot write the image" and leaves nothing behind.
void WriteImageAtomically(const std::string& path, const cv::Mat& image,
                          const std::vector<int>& params = {});

}  // namespace deepcap
