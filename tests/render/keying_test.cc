#include "render/keying.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/sequence.h"
#include "render/mask_iou.h"
#include "synth/background.h"
#include "synth/synthesizer.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

// What a JPEG at the synthesiser's quality does to an image (chroma subsampling, ringing).
cv::Mat ThroughJpeg(const cv::Mat& image) {
  std::vector<uchar> bytes;
  cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, 95});
  return cv::imdecode(bytes, cv::IMREAD_COLOR);
}

// A person-like shape: a head, a torso and two arms, one bent away from the body.
cv::Mat PersonMask(int width, int height) {
  cv::Mat mask(height, width, CV_8U, cv::Scalar(0));
  cv::ellipse(mask, cv::Point(width / 2, height / 5), cv::Size(22, 28), 0, 0, 360, 255, -1);
  cv::rectangle(mask, cv::Rect(width / 2 - 45, height / 5 + 30, 90, 200), 255, -1);
  cv::line(mask, cv::Point(width / 2 - 45, height / 5 + 40), cv::Point(width / 2 - 110, height / 2),
           255, 16);
  cv::line(mask, cv::Point(width / 2 + 45, height / 5 + 40),
           cv::Point(width / 2 + 70, height / 2 + 60), 255, 12);
  return mask;
}

// Grey, skin and dark clothing colours with texture noise, inside `mask`, over `background`.
cv::Mat Composite(const cv::Mat& background, const cv::Mat& mask, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> texture(0.f, 10.f);
  cv::Mat image = background.clone();
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if (!mask.at<uchar>(y, x)) continue;
      const cv::Vec3f base = y < image.rows / 5 + 25 ? cv::Vec3f(120, 150, 200)  // skin
                             : y < image.rows / 2    ? cv::Vec3f(150, 150, 150)  // shirt
                                                     : cv::Vec3f(60, 50, 45);       // trousers
      for (int c = 0; c < 3; ++c)
        image.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<uchar>(base[c] + texture(rng));
    }
  }
  return image;
}

TEST(ChromaKey, KeysAnUnevenSpillingScreenThroughJpeg) {
  const int width = 400, height = 480;
  GreenScreenOptions screen_options;  // fall-off, blotches, noise, spill: the defaults
  const cv::Mat screen = RenderGreenScreen(screen_options, width, height, 5);
  std::mt19937 rng(1);
  const cv::Mat truth = PersonMask(width, height);
  cv::Mat image = Composite(NoisyGreenScreen(screen_options, screen, &rng), truth, 2);
  ApplyGreenSpill(screen_options, truth, screen, &image);
  image = ThroughJpeg(image);
  cv::Mat model;
  const cv::Mat mask = ChromaKey(image, ChromaKeyOptions(), &model);
  const double iou = MaskIoU(mask, truth);
  std::printf("chroma key IoU %.2f %%\n", iou);
  EXPECT_GT(iou, 98.5);
  // The screen model follows the lighting (30 % fall-off, blotches): its green is far closer to
  // the true screen's than the screen's mean green is, over the image and behind the person.
  const double mean_green = cv::mean(screen)[1];
  double error = 0, spread = 0, behind = 0, behind_spread = 0;
  int hidden = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double green = screen.at<cv::Vec3b>(y, x)[1];
      const double e = std::abs(model.at<cv::Vec3b>(y, x)[1] - green);
      error += e;
      spread += std::abs(green - mean_green);
      if (truth.at<uchar>(y, x)) {
        behind += e;
        behind_spread += std::abs(green - mean_green);
        ++hidden;
      }
    }
  }
  std::printf(
      "screen model: mean green error %.1f levels (%.1f behind the person); the screen's green "
      "spreads by %.1f (%.1f)\n",
      error / screen.total(), behind / hidden, spread / screen.total(), behind_spread / hidden);
  EXPECT_LT(error, 0.4 * spread);
  EXPECT_LT(behind, 0.8 * behind_spread);  // interpolated there
  // Without the spill tolerance (the hysteresis band collapsed onto the screen level), the
  // spilled outline is lost.
  ChromaKeyOptions strict;
  strict.spill_level = 0.08;
  strict.screen_level = 0.1;
  EXPECT_LT(MaskIoU(ChromaKey(image, strict), truth), iou - 1.0);
}

TEST(ChromaKey, BlueScreenAndErrors) {
  const int width = 200, height = 240;
  cv::Mat background(height, width, CV_8UC3, cv::Scalar(190, 60, 30));
  const cv::Mat truth = PersonMask(width, height);
  const cv::Mat image = Composite(background, truth, 3);
  ChromaKeyOptions blue;
  blue.screen = ScreenColour::kBlue;
  EXPECT_GT(MaskIoU(ChromaKey(image, blue), truth), 99.0);
  // A green keyer sees no screen in a blue-screen image.
  try {
    ChromaKey(image, ChromaKeyOptions());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("too little screen"));
  }
  EXPECT_THROW(ChromaKey(cv::Mat(10, 10, CV_8U), ChromaKeyOptions()), Error);
}

TEST(SuppressSpill, LimitsTheScreenChannelOnTheForegroundOnly) {
  cv::Mat image(1, 3, CV_8UC3);
  image.at<cv::Vec3b>(0, 0) = cv::Vec3b(100, 160, 120);  // spilled grey: G over max(B, R)
  image.at<cv::Vec3b>(0, 1) = cv::Vec3b(100, 90, 120);   // no spill
  image.at<cv::Vec3b>(0, 2) = cv::Vec3b(40, 175, 30);    // screen, outside the mask
  cv::Mat mask = (cv::Mat_<uchar>(1, 3) << 255, 255, 0);
  SuppressSpill(mask, ScreenColour::kGreen, &image);
  EXPECT_EQ(image.at<cv::Vec3b>(0, 0), cv::Vec3b(100, 120, 120));
  EXPECT_EQ(image.at<cv::Vec3b>(0, 1), cv::Vec3b(100, 90, 120));
  EXPECT_EQ(image.at<cv::Vec3b>(0, 2), cv::Vec3b(40, 175, 30));
}

TEST(CleanMask, DropsSpecksFillsSmallHolesKeepsLargeOnes) {
  cv::Mat mask(200, 200, CV_8U, cv::Scalar(0));
  cv::rectangle(mask, cv::Rect(40, 40, 120, 120), 255, -1);
  cv::rectangle(mask, cv::Rect(60, 60, 5, 5), 0, -1);      // a small hole (25 px)
  cv::rectangle(mask, cv::Rect(100, 100, 40, 40), 0, -1);  // a large one (1600 px)
  cv::rectangle(mask, cv::Rect(5, 5, 2, 2), 255, -1);      // a speck
  MaskCleanup cleanup;
  cleanup.max_hole_px = 100;
  cv::Mat cleaned = mask.clone();
  CleanMask(cleanup, &cleaned);
  EXPECT_EQ(cleaned.at<uchar>(62, 62), 255);
  EXPECT_EQ(cleaned.at<uchar>(120, 120), 0);
  EXPECT_EQ(cleaned.at<uchar>(6, 6), 0);
  EXPECT_EQ(cv::countNonZero(cleaned), 120 * 120 - 1600);
  // An opening of radius 1 removes one-pixel lines; closing bridges one-pixel cracks.
  cv::Mat lines(50, 50, CV_8U, cv::Scalar(0));
  cv::line(lines, cv::Point(0, 25), cv::Point(49, 25), 255, 1);
  cv::rectangle(lines, cv::Rect(5, 5, 20, 10), 255, -1);
  cv::line(lines, cv::Point(15, 5), cv::Point(15, 14), 0, 1);  // a crack through the block
  MaskCleanup morphology{1, 1, 0.0, 0};
  CleanMask(morphology, &lines);
  EXPECT_EQ(lines.at<uchar>(25, 40), 0);
  EXPECT_EQ(lines.at<uchar>(10, 15), 255);
}

// A smooth, colourful stand-in for a photo.
cv::Mat PhotoLike(int width, int height, uint32_t seed) {
  std::mt19937 rng(seed);
  cv::Mat small(6, 8, CV_8UC3);
  cv::randu(small, cv::Scalar::all(20), cv::Scalar::all(235));
  cv::Mat photo;
  cv::resize(small, photo, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  cv::Mat grain(height, width, CV_8UC3);
  cv::randn(grain, cv::Scalar::all(0), cv::Scalar::all(6));
  cv::add(photo, grain, photo, cv::noArray(), CV_8UC3);
  return photo;
}

TEST(BackgroundKey, CleanPlateAndMedianModel) {
  const int width = 400, height = 480;
  const cv::Mat plate = PhotoLike(width, height, 4);
  cv::Mat noise(height, width, CV_8UC3);
  const cv::Mat truth = PersonMask(width, height);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(2));
  cv::Mat image = Composite(plate, truth, 5);
  image = ThroughJpeg(image);
  const double iou = MaskIoU(BackgroundKey(image, plate, BackgroundKeyOptions()), truth);
  std::printf("background key IoU %.2f %%\n", iou);
  EXPECT_GT(iou, 97.0);
  // The median of frames where the person moves across reproduces the plate.
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 5; ++k) {
    cv::Mat shifted;
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, (k - 2) * 90, 0, 1, 0);
    cv::warpAffine(truth, shifted, shift, truth.size(), cv::INTER_NEAREST);
    frames.push_back(Composite(plate, shifted, 10 + k));
  }
  const cv::Mat median = MedianBackground(frames);
  cv::Mat difference;
  cv::absdiff(median, plate, difference);
  EXPECT_LT(cv::countNonZero(difference.reshape(1) > 0), 0.001 * difference.total() * 3);
  EXPECT_THROW(MedianBackground({}), Error);
  EXPECT_THROW(BackgroundKey(image, cv::Mat(10, 10, CV_8UC3), BackgroundKeyOptions()), Error);
}

// The synthetic studio in front of its green screen (datasets/cmu_bcn_greenscreen.json), keyed
// against its exact masks: the bar is a mean IoU of 98 %.
TEST(ChromaKey, GreenScreenRecipeMatchesTheExactMasks) {
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("BVH/01_03.bvh"));
  const std::string dir = testing::TempDir("keying_green_screen");
  SynthOptions options;
  options.recipe = testing::SourcePath("datasets/cmu_bcn_greenscreen.json");
  options.frames = "0:4000:1000";
  options.cameras = 4;
  options.out = dir + "/seq";
  RunSynth(options, nullptr);
  const Sequence sequence = Sequence::Open(options.out);
  double sum = 0, worst = 100, seconds = 0;
  int count = 0;
  for (int c = 0; c < sequence.NumCameras(); ++c) {
    for (int frame : sequence.info().frames) {
      const cv::Mat image = sequence.ReadImage(c, frame);
      const auto start = std::chrono::steady_clock::now();
      const cv::Mat mask = ChromaKey(image, ChromaKeyOptions());
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double iou = MaskIoU(mask, sequence.ReadMask(c, frame));
      sum += iou;
      worst = std::min(worst, iou);
      ++count;
    }
  }
  std::printf("green screen recipe: %d images, IoU mean %.2f %% worst %.2f %%, %.1f ms per image\n",
              count, sum / count, worst, 1000 * seconds / count);
  EXPECT_GE(sum / count, 98.0);
  EXPECT_GE(worst, 96.0);
}

// Static cameras before photos (one per camera for the whole sequence): background subtraction
// against the synthesiser's clean plates, and against each camera's median over the frames.
TEST(BackgroundKey, StaticPhotoBackgroundWithCleanPlatesAndMedianModel) {
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("BVH/01_01.bvh"));
  const std::string photos = "/usr/share/backgrounds/mate/nature";
  DEEPCAP_REQUIRE_FILE(photos);  // Debian's mate-backgrounds
  const std::string dir = testing::TempDir("keying_static_photos");
  nlohmann::json recipe =
      nlohmann::json::parse(std::ifstream(testing::SourcePath("datasets/cmu_bcn_studio.json")));
  recipe["character"] = testing::AssimpModelPath("X/BCN_Epileptic.X");
  recipe["splits"] = {
      {"test", {{"motion", testing::AssimpModelPath("BVH/01_01.bvh")}, {"frames", "0:2700:100"}}}};
  recipe["background"] = {{"photos", photos}, {"per_camera", true}};
  std::ofstream(dir + "/recipe.json") << recipe.dump(1);
  SynthOptions options;
  options.recipe = dir + "/recipe.json";
  options.cameras = 4;
  options.out = dir + "/seq";
  RunSynth(options, nullptr);
  const Sequence sequence = Sequence::Open(options.out);
  const std::vector<int>& frames = sequence.info().frames;
  ASSERT_EQ(frames.size(), 27u);
  for (const bool median : {false, true}) {
    double sum = 0, worst = 100;
    std::vector<double> per_camera(sequence.NumCameras(), 0.0);
    int count = 0;
    for (int c = 0; c < sequence.NumCameras(); ++c) {
      cv::Mat background;
      if (median) {
        std::vector<cv::Mat> images;
        for (int frame : frames) images.push_back(sequence.ReadImage(c, frame));
        background = MedianBackground(images);
      } else {
        background = cv::imread(CleanPlatePath(options.out, sequence.rig().cameras[c].name));
      }
      for (size_t i = 0; i < frames.size(); i += 4) {
        const double iou = MaskIoU(
            BackgroundKey(sequence.ReadImage(c, frames[i]), background, BackgroundKeyOptions()),
            sequence.ReadMask(c, frames[i]));
        sum += iou;
        per_camera[c] += iou;
        worst = std::min(worst, iou);
        ++count;
      }
    }
    std::printf("static photos, %s: %d images, IoU mean %.2f %% worst %.2f %%\n",
                median ? "median of 27 frames" : "clean plates", count, sum / count, worst);
    for (int c = 0; c < sequence.NumCameras(); ++c) {
      const double mean = per_camera[c] / (count / sequence.NumCameras());
      std::printf("  %s: %.2f %%\n", sequence.rig().cameras[c].name.c_str(), mean);
      // The median needs the person to move across the view: cam01 and cam03 see 01_01's walk
      // from the side; cam00 and cam02 look along it, and the person's frequent place stays in
      // their medians (clean plates then).
      if (!median || c % 2 == 1) EXPECT_GE(mean, 95.0) << sequence.rig().cameras[c].name;
    }
  }
}

}  // namespace
}  // namespace deepcap
