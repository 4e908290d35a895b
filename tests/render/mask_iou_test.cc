#include "render/mask_iou.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

TEST(MaskIoU, TwoSquaresOverlappingByHalf) {
  cv::Mat a = cv::Mat::zeros(40, 40, CV_8U), b = cv::Mat::zeros(40, 40, CV_8U);
  a(cv::Rect(5, 5, 10, 10)).setTo(255);
  b(cv::Rect(10, 5, 10, 10)).setTo(255);
  EXPECT_NEAR(MaskIoU(a, b), 100.0 * 50 / 150, 1e-12);
  EXPECT_DOUBLE_EQ(MaskIoU(a, a), 100.0);
  EXPECT_DOUBLE_EQ(MaskIoU(cv::Mat::zeros(4, 4, CV_8U), cv::Mat::zeros(4, 4, CV_8U)), 100.0);
  EXPECT_DOUBLE_EQ(MaskIoU(a, cv::Mat::zeros(40, 40, CV_8U)), 0.0);
}

TEST(MaskIoU, AnyNonZeroValueIsForeground) {
  // 1 & 2 share no bit: a bitwise intersection would miss these pixels.
  const cv::Mat ones(3, 3, CV_8U, cv::Scalar(1)), twos(3, 3, CV_8U, cv::Scalar(2));
  EXPECT_DOUBLE_EQ(MaskIoU(ones, twos), 100.0);
}

TEST(MaskIoU, RejectsOtherSizesAndTypes) {
  EXPECT_THROW(MaskIoU(cv::Mat::zeros(4, 4, CV_8U), cv::Mat::zeros(4, 5, CV_8U)), Error);
  EXPECT_THROW(MaskIoU(cv::Mat::zeros(4, 4, CV_8U), cv::Mat::zeros(4, 4, CV_32F)), Error);
}

}  // namespace
}  // namespace deepcap
