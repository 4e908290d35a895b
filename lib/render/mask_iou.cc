#include "render/mask_iou.h"

#include <cstdint>

#include "core/error.h"

namespace deepcap {

double MaskIoU(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != CV_8U || b.type() != CV_8U) {
    throw Error("IoU: expected two CV_8U masks of one size");
  }
  int64_t intersection = 0, union_count = 0;
  for (int y = 0; y < a.rows; ++y) {
    const uint8_t* pa = a.ptr<uint8_t>(y);
    const uint8_t* pb = b.ptr<uint8_t>(y);
    for (int x = 0; x < a.cols; ++x) {
      const bool ia = pa[x] != 0, ib = pb[x] != 0;
      intersection += ia & ib;
      union_count += ia | ib;
    }
  }
  if (union_count == 0) return 100.0;
  return 100.0 * static_cast<double>(intersection) / static_cast<double>(union_count);
}

}  // namespace deepcap
