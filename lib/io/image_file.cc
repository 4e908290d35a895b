#include "io/image_file.h"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace deepcap {

void WriteImageAtomically(const std::string& path, const cv::Mat& image,
                          const std::vector<int>& params) {
  const std::string temporary = TemporaryPathFor(path);
  bool written = false;
  try {
    written = cv::imwrite(temporary, image, params);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) {
    std::remove(temporary.c_str());
    throw Error(path + ": cannot write the image");
  }
  RenameFile(temporary, path);
}

}  // namespace deepcap
