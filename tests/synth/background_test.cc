#include "synth/background.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const nlohmann::json& background) {
  try {
    ReadBackground(background, "/recipes/r.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Background, RecipeValuesAreReadAndChecked) {
  EXPECT_EQ(ReadBackground("green", "/r/x.json").kind, BackgroundOptions::Kind::kFlatGreen);
  const BackgroundOptions photos = ReadBackground("photos", "/r/x.json");
  EXPECT_EQ(photos.kind, BackgroundOptions::Kind::kPhotos);
  EXPECT_EQ(photos.folder, "/r/photos");  // relative to the recipe
  EXPECT_FALSE(photos.IsStatic());
  const BackgroundOptions static_photos =
      ReadBackground({{"photos", "/abs/dir"}, {"per_camera", true}}, "/r/x.json");
  EXPECT_EQ(static_photos.folder, "/abs/dir");
  EXPECT_TRUE(static_photos.IsStatic());
  const BackgroundOptions screen = ReadBackground(
      {{"green_screen", {{"colour_bgr", {10, 200, 20}}, {"spill", 0.1}}}}, "/r/x.json");
  EXPECT_EQ(screen.kind, BackgroundOptions::Kind::kGreenScreen);
  EXPECT_EQ(screen.screen.colour_bgr, Eigen::Vector3d(10, 200, 20));
  EXPECT_EQ(screen.screen.spill, 0.1);
  EXPECT_EQ(screen.screen.falloff, GreenScreenOptions().falloff);  // absent: the default
  EXPECT_TRUE(screen.IsStatic());

  EXPECT_THAT(ErrorOf(3), HasSubstr("/recipes/r.json: \"background\": expected \"green\""));
  EXPECT_THAT(ErrorOf({{"green_screen", {{"spill", 2}}}}),
              HasSubstr("\"green_screen\": \"spill\": expected a number in [0"));
  EXPECT_THAT(ErrorOf({{"green_screen", {{"colour_bgr", {1, 2}}}}}),
              HasSubstr("\"colour_bgr\": expected three numbers"));
  EXPECT_THAT(ErrorOf({{"green_screen", {{"spil", 0.2}}}}), HasSubstr("unknown key \"spil\""));
  EXPECT_THAT(ErrorOf({{"photos", "d"}, {"per_camera", "yes"}}),
              HasSubstr("\"per_camera\": expected true or false"));
  EXPECT_THAT(ErrorOf({{"folder", "d"}}), HasSubstr("{\"photos\": DIR"));
}

TEST(Background, GreenScreenIsUnevenPerCameraAndNoisyPerFrame) {
  GreenScreenOptions options;
  const cv::Mat a = RenderGreenScreen(options, 320, 240, 1);
  EXPECT_EQ(cv::norm(a, RenderGreenScreen(options, 320, 240, 1), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, RenderGreenScreen(options, 320, 240, 2), cv::NORM_INF), 10.0);
  // Green everywhere, brighter inside than at the corners (the lights' fall-off), and uneven.
  std::vector<cv::Mat> channels;
  cv::split(a, channels);
  double lo, hi;
  cv::minMaxLoc(channels[1], &lo, &hi);
  EXPECT_LE(hi, options.colour_bgr[1] * (1 + 3 * options.unevenness));
  EXPECT_GT(hi - lo, 0.2 * options.colour_bgr[1]);
  cv::Mat excess = channels[1] - cv::max(channels[0], channels[2]);
  cv::minMaxLoc(excess, &lo, &hi);
  EXPECT_GT(lo, 40.0);
  const double corners =
      (cv::mean(a(cv::Rect(0, 0, 20, 20)))[1] + cv::mean(a(cv::Rect(300, 220, 20, 20)))[1]) / 2;
  EXPECT_LT(corners, cv::mean(a(cv::Rect(100, 80, 120, 80)))[1]);
  // Noise: zero mean, the asked sigma (in green, far from clipping); none when sigma is 0.
  std::mt19937 rng(3);
  cv::Mat noisy = NoisyGreenScreen(options, a, &rng), difference;
  cv::subtract(noisy, a, difference, cv::noArray(), CV_32FC3);
  cv::Mat green_difference;
  cv::extractChannel(difference, green_difference, 1);
  cv::Scalar mean, sigma;
  cv::meanStdDev(green_difference, mean, sigma);
  EXPECT_NEAR(mean[0], 0.0, 0.1);
  EXPECT_NEAR(sigma[0], options.noise_sigma, 0.2);
  GreenScreenOptions quiet;
  quiet.noise_sigma = 0;
  EXPECT_EQ(cv::norm(NoisyGreenScreen(quiet, a, &rng), a, cv::NORM_INF), 0.0);
}

TEST(Background, SpillTintsTheOutlineAndFadesInside) {
  GreenScreenOptions options;
  options.spill = 0.4;
  options.spill_width_px = 3;
  const cv::Mat screen(60, 60, CV_8UC3, cv::Scalar(40, 180, 30));
  cv::Mat coverage(60, 60, CV_8U, cv::Scalar(0));
  cv::rectangle(coverage, cv::Rect(10, 10, 40, 40), 255, -1);
  cv::Mat image(60, 60, CV_8UC3, cv::Scalar(100, 100, 100));
  const cv::Mat before = image.clone();
  ApplyGreenSpill(options, coverage, screen, &image);
  // The outline pixel mixes 40 % of the screen in; the centre keeps its colour; the background
  // is not touched.
  EXPECT_EQ(image.at<cv::Vec3b>(30, 10), cv::Vec3b(76, 132, 72));
  EXPECT_EQ(image.at<cv::Vec3b>(30, 30), before.at<cv::Vec3b>(30, 30));
  EXPECT_EQ(image.at<cv::Vec3b>(5, 5), before.at<cv::Vec3b>(5, 5));
  EXPECT_GT(image.at<cv::Vec3b>(30, 11)[1], image.at<cv::Vec3b>(30, 14)[1]);
  EXPECT_THROW(ApplyGreenSpill(options, coverage, screen, &coverage), Error);
}

}  // namespace
}  // namespace deepcap
