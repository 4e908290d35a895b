#include "render/mask_contour.h"

#include "core/error.h"

namespace deepcap {

std::vector<Eigen::Vector2d> MaskContourPixels(const cv::Mat& mask) {
  if (mask.type() != CV_8U) throw Error("MaskContourPixels: expected a CV_8U mask");
  std::vector<Eigen::Vector2d> contour;
  for (int y = 0; y < mask.rows; ++y) {
    const unsigned char* row = mask.ptr<unsigned char>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (!row[x]) continue;
      const bool edge = x == 0 || y == 0 || x == mask.cols - 1 || y == mask.rows - 1 ||
                        !row[x - 1] || !row[x + 1] || !mask.ptr<unsigned char>(y - 1)[x] ||
                        !mask.ptr<unsigned char>(y + 1)[x];
      if (edge) contour.emplace_back(x, y);
    }
  }
  return contour;
}

}  // namespace deepcap
