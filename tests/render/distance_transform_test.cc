#include "render/distance_transform.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/error.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

// 20 x 20 with foreground pixels 5..14 in both directions.
cv::Mat SquareMask() {
  cv::Mat mask = cv::Mat::zeros(20, 20, CV_8U);
  mask(cv::Rect(5, 5, 10, 10)).setTo(255);
  return mask;
}

cv::Mat DiskMask(int width, int height, double cx, double cy, double radius) {
  cv::Mat mask = cv::Mat::zeros(height, width, CV_8U);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (std::hypot(x - cx, y - cy) <= radius) mask.at<uchar>(y, x) = 1;  // any non-zero
  return mask;
}

TEST(DistanceFieldTest, HandComputedValuesOnASquare) {
  const DistanceField field(SquareMask());
  ASSERT_EQ(field.width(), 20);
  ASSERT_EQ(field.height(), 20);
  const cv::Mat d = field.Dense();
  EXPECT_FLOAT_EQ(d.at<float>(10, 10), -4.5f);                  // 5 px to background column 15
  EXPECT_FLOAT_EQ(d.at<float>(10, 2), 2.5f);                    // 3 px to foreground column 5
  EXPECT_NEAR(d.at<float>(2, 2), std::sqrt(18.0) - 0.5, 1e-4);  // to the corner pixel (5, 5)
  EXPECT_FLOAT_EQ(d.at<float>(5, 5), -0.5f);
  EXPECT_FLOAT_EQ(d.at<float>(5, 4), 0.5f);
  EXPECT_FLOAT_EQ(d.at<float>(7, 6), -1.5f);
  EXPECT_NEAR(d.at<float>(19, 19), std::sqrt(50.0) - 0.5, 1e-4);
  // Bilinear between pixels, clamped outside the image.
  EXPECT_NEAR(field.Value({4.5, 10}), 0.0, 1e-9);
  EXPECT_NEAR(field.Value({2.25, 10}), 0.75 * 2.5 + 0.25 * 1.5, 1e-6);
  EXPECT_NEAR(field.Value({-7, 10}), d.at<float>(10, 0), 1e-6);
  EXPECT_NEAR(field.Value({10, 25}), d.at<float>(19, 10), 1e-6);
  EXPECT_TRUE(field.IsForeground({10, 10}));
  EXPECT_TRUE(field.IsForeground({4.6, 10}));  // nearest pixel 5
  EXPECT_FALSE(field.IsForeground({4.4, 10}));
  EXPECT_FALSE(field.IsForeground({-1, 10}));
  EXPECT_FALSE(field.IsForeground({std::nan(""), 10}));
}

// The whole image's transform, as the field was computed before it kept only the mask's box.
cv::Mat WholeImageField(const cv::Mat& mask) {
  cv::Mat foreground, background, inside, outside;
  cv::compare(mask, 0, foreground, cv::CMP_NE);
  cv::bitwise_not(foreground, background);
  cv::distanceTransform(foreground, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::distanceTransform(background, outside, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::Mat d(mask.size(), CV_32F);
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      d.at<float>(y, x) = foreground.at<uchar>(y, x) ? 0.5f - inside.at<float>(y, x)
                                                     : outside.at<float>(y, x) - 0.5f;
  return d;
}

TEST(DistanceFieldTest, EqualsTheWholeImageTransformEverywhere) {
  // Blobs far from the border (pixels outside the transformed box), one touching it, a thin
  // shape with holes, and random speckle.
  std::vector<cv::Mat> masks = {DiskMask(300, 200, 150.2, 90.7, 12.5),
                                DiskMask(200, 150, 3.0, 140.0, 20.0)};
  cv::Mat ring = DiskMask(240, 180, 100, 100, 40);
  cv::circle(ring, {100, 100}, 20, 0, -1);
  cv::line(ring, {10, 170}, {230, 120}, 1, 1);
  masks.push_back(ring);
  cv::Mat speckle = cv::Mat::zeros(120, 160, CV_8U);
  std::mt19937 rng(5);
  for (int i = 0; i < 30; ++i) speckle.at<uchar>(40 + rng() % 40, 50 + rng() % 60) = 255;
  masks.push_back(speckle);
  for (const cv::Mat& mask : masks) {
    const DistanceField field(mask);
    const cv::Mat whole = WholeImageField(mask);
    cv::Mat sobel_x, sobel_y;
    cv::Sobel(whole, sobel_x, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
    cv::Sobel(whole, sobel_y, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
    int outside_box = 0;
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        ASSERT_EQ(field.At(x, y), whole.at<float>(y, x)) << x << ", " << y;
        EXPECT_EQ(field.IsForeground(Eigen::Vector2d(x, y)), mask.at<uchar>(y, x) != 0);
        // The same Sobel sums in another order: equal to float rounding.
        const Eigen::Vector2d g(sobel_x.at<float>(y, x), sobel_y.at<float>(y, x));
        if (g.norm() > 0)
          EXPECT_LT((field.OutwardNormal(Eigen::Vector2d(x, y)) - g.normalized()).norm(), 1e-4);
        outside_box += whole.at<float>(y, x) > DistanceField::kMargin + 1;
      }
    }
    if (&mask == &masks.front()) EXPECT_GT(outside_box, mask.rows * mask.cols / 2);
  }
}

TEST(DistanceFieldTest, ZeroCrossingHalfWayAcrossTheContour) {
  const cv::Mat mask = DiskMask(80, 60, 41.3, 28.6, 17.2);
  const DistanceField field(mask);
  int pairs = 0;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x + 1 < mask.cols; ++x) {
      for (const cv::Point step : {cv::Point(1, 0), cv::Point(0, 1)}) {
        const cv::Point q(x + step.x, y + step.y);
        if (q.y >= mask.rows || (mask.at<uchar>(y, x) != 0) == (mask.at<uchar>(q) != 0)) continue;
        const Eigen::Vector2d mid(x + 0.5 * step.x, y + 0.5 * step.y);
        EXPECT_NEAR(field.Value(mid), 0.0, 1e-6);
        const double sign = mask.at<uchar>(y, x) ? -1 : 1;
        EXPECT_FLOAT_EQ(field.At(x, y), 0.5f * sign);
        ++pairs;
      }
    }
  }
  EXPECT_GT(pairs, 100);
}

TEST(DistanceFieldTest, SignsInsideAndOutside) {
  const cv::Mat mask = DiskMask(80, 60, 41.3, 28.6, 17.2);
  const DistanceField field(mask);
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      const float d = field.At(x, y);
      if (mask.at<uchar>(y, x)) {
        EXPECT_LE(d, -0.5f);
      } else {
        EXPECT_GE(d, 0.5f);
      }
      // Close to the exact distance to the circle, up to the half-pixel offset and pixelation.
      EXPECT_NEAR(d, std::hypot(x - 41.3, y - 28.6) - 17.2, 1.0);
    }
  }
}

TEST(DistanceFieldTest, GradientMatchesFiniteDifferences) {
  const DistanceField field(DiskMask(80, 60, 41.3, 28.6, 17.2));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.01, 78.99), uy(0.01, 58.99);
  const double h = 1e-5;
  for (int i = 0; i < 1000; ++i) {
    Eigen::Vector2d p(ux(rng), uy(rng));
    // Keep the finite-difference stencil inside one bilinear cell (the interpolant has kinks on
    // the pixel grid).
    for (int k = 0; k < 2; ++k) {
      const double frac = p[k] - std::floor(p[k]);
      if (frac < 2 * h || frac > 1 - 2 * h) p[k] += 0.5;
    }
    Eigen::Vector2d gradient;
    const double value = field.ValueAndGradient(p, &gradient);
    EXPECT_DOUBLE_EQ(value, field.Value(p));
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d plus = p, minus = p;
      plus[k] += h;
      minus[k] -= h;
      const double numeric = (field.Value(plus) - field.Value(minus)) / (2 * h);
      EXPECT_NEAR(gradient[k], numeric, 1e-6) << "at " << p.transpose() << ", axis " << k;
    }
  }
  // Clamped outside the image: no change across the border.
  Eigen::Vector2d gradient;
  field.ValueAndGradient({-3, 20.5}, &gradient);
  EXPECT_EQ(gradient[0], 0.0);
  EXPECT_NE(gradient[1], 0.0);
}

TEST(DistanceFieldTest, OutwardNormalPointsAwayFromTheForeground) {
  const Eigen::Vector2d centre(41.3, 28.6);
  const DistanceField field(DiskMask(80, 60, centre[0], centre[1], 17.2));
  for (int k = 0; k < 64; ++k) {
    const double angle = 2 * M_PI * k / 64;
    const Eigen::Vector2d radial(std::cos(angle), std::sin(angle));
    for (double r : {12.0, 17.0, 22.0}) {  // inside, on and outside the contour
      const Eigen::Vector2d n = field.OutwardNormal(centre + r * radial);
      EXPECT_NEAR(n.norm(), 1.0, 1e-6);
      EXPECT_GT(n.dot(radial), 0.9) << "angle " << angle << ", radius " << r;
    }
  }
  EXPECT_LT(field.OutwardNormal({-10, 28.6})[0], -0.9);  // clamped to pixel (0, 29): points left
}

TEST(DistanceFieldTest, MasksWithoutContour) {
  const DistanceField empty(cv::Mat::zeros(10, 12, CV_8U));
  EXPECT_FLOAT_EQ(empty.At(4, 3), 22.0f);
  EXPECT_FALSE(empty.IsForeground({3, 4}));
  EXPECT_EQ(empty.OutwardNormal({3, 4}), Eigen::Vector2d::Zero());
  const DistanceField full(cv::Mat(10, 12, CV_8U, cv::Scalar(255)));
  EXPECT_FLOAT_EQ(full.Value({3.5, 4.5}), -22.0f);
  EXPECT_TRUE(full.IsForeground({3, 4}));
}

TEST(DistanceFieldTest, RejectsBadMasks) {
  for (const cv::Mat& mask : {cv::Mat(), cv::Mat(cv::Mat::zeros(4, 4, CV_32F))}) {
    try {
      DistanceField field(mask);
      FAIL() << "expected an error";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("CV_8U"));
    }
  }
}

}  // namespace
}  // namespace deepcap
