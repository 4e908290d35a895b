#include "learn/crop.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace deepcap {
namespace {

TEST(Crop, BoxHoldsTheDetectionsWithTheMargin) {
  // Detections spanning x 100..300, y 50..450 (one below the threshold, one not finite).
  const std::vector<Eigen::Vector3d> detections = {
      {100, 200, 0.9}, {300, 50, 0.5}, {200, 450, 1.0}, {900, 900, 0.2}, {NAN, 10, 0.9}};
  CropBox box;
  ASSERT_TRUE(CropAroundDetections(detections, 0.25, 0.4, &box));
  EXPECT_DOUBLE_EQ(box.size, 400 * 1.25);
  EXPECT_DOUBLE_EQ(box.x0 + box.size / 2, 200);  // centred on the bounding box
  EXPECT_DOUBLE_EQ(box.y0 + box.size / 2, 250);
  // The box's edges map to the crop's edges, its centre to the crop's centre.
  const Eigen::Vector2d centre = box.ToCrop({200, 250}, 128);
  EXPECT_NEAR(centre.x(), 63.5, 1e-12);
  EXPECT_NEAR(centre.y(), 63.5, 1e-12);
  EXPECT_NEAR(box.ToCrop({box.x0, box.y0}, 128).x(), -0.5, 1e-12);
  EXPECT_NEAR(box.ToCrop({box.x0 + box.size, box.y0}, 128).x(), 127.5, 1e-12);
  EXPECT_FALSE(CropAroundDetections({{1, 2, 0.1}}, 0.2, 0.4, &box));
}

TEST(Crop, ImageLandsWhereToCropSaysAndTheBackgroundIsBlack) {
  // A white dot at (300, 200) in a grey image; the mask keeps a disc around it.
  cv::Mat image(400, 500, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::circle(image, cv::Point(300, 200), 3, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
  cv::circle(mask, cv::Point(300, 200), 40, cv::Scalar(255), cv::FILLED);
  CropBox box{220, 150, 160};
  const cv::Mat crop = CropImage(image, mask, box, 64);
  ASSERT_EQ(crop.size(), cv::Size(64, 64));
  const Eigen::Vector2d dot = box.ToCrop({300, 200}, 64);
  const cv::Vec3b at = crop.at<cv::Vec3b>(static_cast<int>(std::lround(dot.y())),
                                          static_cast<int>(std::lround(dot.x())));
  EXPECT_GT(at[0], 200);
  EXPECT_EQ(crop.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));    // masked out
  const Eigen::Vector2d inside = box.ToCrop({300, 225}, 64);  // grey, inside the mask
  EXPECT_EQ(crop.at<cv::Vec3b>(static_cast<int>(inside.y()), static_cast<int>(inside.x())),
            cv::Vec3b(90, 90, 90));
  EXPECT_THROW(CropImage(image, cv::Mat::zeros(3, 3, CV_8U), box, 64), Error);
}

TEST(Crop, JitterIsSeededKeepsTheBackgroundAndChangesColours) {
  cv::Mat image(32, 32, CV_8UC3, cv::Scalar(40, 120, 200));
  image(cv::Rect(0, 0, 8, 8)) = cv::Scalar(0, 0, 0);  // background
  cv::Mat a = image.clone(), b = image.clone(), c = image.clone();
  std::mt19937 one(7), same(7), other(8);
  JitterColours(ColourJitter(), &one, &a);
  JitterColours(ColourJitter(), &same, &b);
  JitterColours(ColourJitter(), &other, &c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, image, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::countNonZero(a(cv::Rect(0, 0, 8, 8)).reshape(1)), 0);
  // No jitter: the image is unchanged but for rounding.
  cv::Mat d = image.clone();
  JitterColours(ColourJitter{0, 0, 0, 0}, &one, &d);
  EXPECT_LE(cv::norm(d, image, cv::NORM_INF), 2.0);
}

// The centroid of the bright pixels of a crop.
Eigen::Vector2d BrightCentroid(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(grey > 128, true);
  return Eigen::Vector2d(m.m10 / m.m00, m.m01 / m.m00);
}

TEST(Crop, GeometryJitterZoomsAboutTheCentreAndShiftsWithinItsRange) {
  // A 65 px crop (centre pixel 32) with a bright 3 x 3 square centred at (52, 22).
  cv::Mat image(65, 65, CV_8UC3, cv::Scalar(90, 90, 90));
  image(cv::Rect(51, 21, 3, 3)) = cv::Scalar(255, 255, 255);
  const Eigen::Vector2d centre(32, 32), dot = BrightCentroid(image);
  ASSERT_NEAR((dot - Eigen::Vector2d(52, 22)).norm(), 0.0, 1e-9);

  cv::Mat same = image.clone();
  std::mt19937 rng(3);
  JitterCropGeometry({0, 0}, &rng, &same);
  EXPECT_EQ(cv::norm(same, image, cv::NORM_INF), 0.0);

  // Zoom alone: the dot moves along the ray from the centre, by a factor within the range.
  for (uint32_t seed = 0; seed < 5; ++seed) {
    cv::Mat zoomed = image.clone();
    std::mt19937 zoom_rng(seed);
    JitterCropGeometry({0.2, 0}, &zoom_rng, &zoomed);
    const Eigen::Vector2d moved = BrightCentroid(zoomed) - centre, before = dot - centre;
    const double factor = moved.norm() / before.norm();
    EXPECT_GE(factor, 0.8 - 0.02);
    EXPECT_LE(factor, 1.2 + 0.02);
    EXPECT_NEAR(moved.normalized().dot(before.normalized()), 1.0, 1e-3) << seed;
  }
  // Shift alone: the dot moves by at most shift x side per axis; seeded.
  cv::Mat a = image.clone(), b = image.clone();
  std::mt19937 one(9), again(9);
  JitterCropGeometry({0, 0.1}, &one, &a);
  JitterCropGeometry({0, 0.1}, &again, &b);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  const Eigen::Vector2d shift = BrightCentroid(a) - dot;
  EXPECT_GT(shift.norm(), 0.0);
  EXPECT_LE(shift.cwiseAbs().maxCoeff(), 0.1 * 65 + 0.02);
  // What comes in from outside is black: a zoom out blackens the corners.
  int zoom_outs = 0;
  for (uint32_t seed = 0; seed < 8; ++seed) {
    cv::Mat out = image.clone();
    std::mt19937 zoom_rng(seed);
    JitterCropGeometry({0.5, 0}, &zoom_rng, &out);
    if ((BrightCentroid(out) - centre).norm() >= (dot - centre).norm()) continue;
    ++zoom_outs;
    EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0)) << seed;
  }
  EXPECT_GT(zoom_outs, 0);
  cv::Mat out(4, 5, CV_8UC3);
  std::mt19937 small(1);
  EXPECT_THROW(JitterCropGeometry({0.1, 0}, &small, &out), Error);
}

TEST(Crop, AugmentCropCopiesThenJittersColoursThenGeometryFromOneStream) {
  cv::Mat crop(33, 33, CV_8UC3, cv::Scalar(40, 120, 200));
  crop(cv::Rect(20, 5, 4, 4)) = cv::Scalar(255, 255, 255);
  std::mt19937 rng(4);
  const cv::Mat plain = AugmentCrop(crop, false, {0, 0}, &rng);
  EXPECT_EQ(cv::norm(plain, crop, cv::NORM_INF), 0.0);
  EXPECT_NE(plain.data, crop.data);  // a copy: the cache is never written
  cv::Mat expected = crop.clone();
  std::mt19937 a(7), b(7);
  JitterColours(ColourJitter(), &a, &expected);
  JitterCropGeometry({0.1, 0.05}, &a, &expected);
  const cv::Mat augmented = AugmentCrop(crop, true, {0.1, 0.05}, &b);
  EXPECT_EQ(cv::norm(augmented, expected, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(augmented, crop, cv::NORM_INF), 0.0);
  EXPECT_EQ(a(), b());  // both drew the same numbers
}

TEST(Crop, GeometricJitterReportsTheMapItApplied) {
  // A white dot lands where the reported map sends its centre; without jitter the map is 1.
  cv::Mat crop = cv::Mat::zeros(65, 65, CV_8UC3);
  cv::circle(crop, cv::Point(20, 40), 2, cv::Scalar::all(255), cv::FILLED);
  std::mt19937 rng(11);
  cv::Matx23d map;
  AugmentCrop(crop, true, {0, 0}, &rng, &map);
  EXPECT_EQ(map, cv::Matx23d(1, 0, 0, 0, 1, 0));
  for (int trial = 0; trial < 5; ++trial) {
    const cv::Mat out = AugmentCrop(crop, false, {0.3, 0.1}, &rng, &map);
    EXPECT_NE(map, cv::Matx23d(1, 0, 0, 0, 1, 0));
    const cv::Vec2d to = map * cv::Vec3d(20, 40, 1);
    cv::Mat grey;
    cv::cvtColor(out, grey, cv::COLOR_BGR2GRAY);
    cv::Point brightest;
    cv::minMaxLoc(grey, nullptr, nullptr, nullptr, &brightest);
    EXPECT_NEAR(brightest.x, to[0], 1.5) << trial;
    EXPECT_NEAR(brightest.y, to[1], 1.5) << trial;
  }
}

TEST(Crop, ComposedMapsApplyTheInnerFirst) {
  const cv::Matx23d inner(2, 0, 3, 0, 0.5, -1), outer(0.5, 0, 10, 0, 3, 2);
  const cv::Vec3d p(4, 6, 1);
  const cv::Vec2d once = inner * p;
  const cv::Vec2d expected = outer * cv::Vec3d(once[0], once[1], 1);
  const cv::Vec2d composed = ComposeAffine(outer, inner) * p;
  EXPECT_NEAR(composed[0], expected[0], 1e-12);
  EXPECT_NEAR(composed[1], expected[1], 1e-12);
  // The crop map of a box is ToCrop's.
  const CropBox box{100, 50, 300};
  const cv::Vec2d mapped = CropFromImage(box, 64) * cv::Vec3d(170, 220, 1);
  EXPECT_NEAR(mapped[0], box.ToCrop({170, 220}, 64).x(), 1e-12);
  EXPECT_NEAR(mapped[1], box.ToCrop({170, 220}, 64).y(), 1e-12);
}

}  // namespace
}  // namespace deepcap
