#include "io/image_file.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace deepcap {

void WriteImageAtomically(const std::string& path, const cv::Mat& image,
                          const std::vector<int>& params) {
  // Encoded in memory, then written by WriteStringAtomically: cv::imwrite leaves a failing
  // fclose (a full disk) unreported, our writer checks the stream after the flush and the close.
  std::vector<uchar> encoded;
  bool ok = false;
  try {
    ok = cv::imencode(std::filesystem::path(path).extension().string(), image, encoded, params);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw Error(path + ": cannot write the image (cannot encode it)");
  WriteStringAtomically(path, std::string(encoded.begin(), encoded.end()));
}

cv::Mat ReadImageFile(const std::string& path, int flags, const std::string& what) {
  cv::Mat image;
  try {
    image = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw Error(path + ": expected " + what +
                " OpenCV can read, found an error: " + PrintableExcerpt(e.err, 120));
  }
  if (image.empty()) throw Error(path + ": expected " + what + " OpenCV can read");
  return image;
}

}  // namespace deepcap
