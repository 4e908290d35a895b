#include "synth/appearance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace deepcap {
namespace {

TEST(Appearance, IdentityLeavesTheImageAndEachStepDoesWhatItSays) {
  cv::Mat image(40, 50, CV_8UC3, cv::Scalar(40, 100, 200));  // B, G, R
  std::mt19937 rng(1);
  cv::Mat same = image.clone();
  ApplyCameraResponse(AppearanceOptions(), &rng, &same);
  EXPECT_EQ(cv::norm(same, image, cv::NORM_INF), 0.0);

  AppearanceOptions warm;
  warm.white_balance = Eigen::Vector3d(1.2, 1.0, 0.5);  // R up, B down
  cv::Mat balanced = image.clone();
  ApplyCameraResponse(warm, &rng, &balanced);
  EXPECT_EQ(balanced.at<cv::Vec3b>(3, 4), cv::Vec3b(20, 100, 240));

  AppearanceOptions gamma;
  gamma.gamma = 2.0;
  cv::Mat brighter = image.clone();
  ApplyCameraResponse(gamma, &rng, &brighter);
  EXPECT_EQ(brighter.at<cv::Vec3b>(0, 0)[1],
            cv::saturate_cast<uchar>(255.0 * std::sqrt(100.0 / 255.0)));

  AppearanceOptions noisy;
  noisy.noise_sigma = 5.0;
  cv::Mat a = image.clone(), b = image.clone();
  std::mt19937 one(3), again(3);
  ApplyCameraResponse(noisy, &one, &a);
  ApplyCameraResponse(noisy, &again, &b);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);  // seeded
  cv::Mat difference;
  a.convertTo(difference, CV_32FC3);
  image.convertTo(b, CV_32FC3);
  difference -= b;
  cv::Scalar mean, stddev;
  cv::meanStdDev(difference.reshape(1), mean, stddev);
  EXPECT_NEAR(stddev[0], 5.0, 0.5);  // rounding adds ~0.3 levels
  EXPECT_NEAR(mean[0], 0.0, 0.3);
}

TEST(Appearance, RecipeObjectIsReadAndCheckedWithItsFile) {
  const AppearanceOptions a = ReadAppearance(
      {{"light_direction", {0, -2, 0}}, {"gamma", 1.4}, {"white_balance", {1.1, 1, 0.8}}},
      "wild.json");
  ASSERT_TRUE(a.light_in_world.has_value());
  EXPECT_NEAR((*a.light_in_world - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.gamma, 1.4);
  EXPECT_DOUBLE_EQ(a.ambient, 0.35);
  try {
    ReadAppearance({{"gamma", -1}}, "wild.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("wild.json: \"appearance\": \"gamma\""),
              std::string::npos);
  }
  EXPECT_THROW(ReadAppearance({{"white_balance", {1, 1}}}, "w.json"), Error);
  EXPECT_THROW(ReadAppearance({{"light_direction", {0, 0, 0}}}, "w.json"), Error);
}

}  // namespace
}  // namespace deepcap
