#include "render/mask_contour.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

TEST(MaskContour, SquareGivesItsRing) {
  // A 4 x 4 square at (2..5, 3..6) in a 10 x 10 image: 12 ring pixels, the 4 inner ones not.
  cv::Mat mask = cv::Mat::zeros(10, 10, CV_8U);
  mask(cv::Rect(2, 3, 4, 4)) = 255;
  const std::vector<Eigen::Vector2d> contour = MaskContourPixels(mask);
  ASSERT_EQ(contour.size(), 12u);
  for (const Eigen::Vector2d& p : contour) {
    const bool inner = p.x() >= 3 && p.x() <= 4 && p.y() >= 4 && p.y() <= 5;
    EXPECT_FALSE(inner) << p.transpose();
    EXPECT_TRUE(p.x() >= 2 && p.x() <= 5 && p.y() >= 3 && p.y() <= 6) << p.transpose();
  }
  EXPECT_EQ(contour.front(), Eigen::Vector2d(2, 3));  // row-major order
}

TEST(MaskContour, ImageBorderCountsAsContour) {
  const cv::Mat full(3, 3, CV_8U, cv::Scalar(1));
  EXPECT_EQ(MaskContourPixels(full).size(), 8u);  // all but the centre
  EXPECT_TRUE(MaskContourPixels(cv::Mat::zeros(5, 5, CV_8U)).empty());
}

TEST(MaskContour, RejectsOtherTypes) {
  EXPECT_THROW(MaskContourPixels(cv::Mat::zeros(3, 3, CV_32F)), Error);
}

}  // namespace
}  // namespace deepcap
