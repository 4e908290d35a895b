// The reduced-resolution silhouettes of DefNet's training: scaled cameras cast the same rays
// through corresponding pixels, masks resample by area, and the cache holds the sequence's masks.
#include "learn/silhouette_cache.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "core/error.h"
#include "small_ddc_recipe.h"

namespace deepcap {
namespace {

Camera TestCamera() {
  Camera camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = 800;
  camera.fy = 790;
  camera.cx = 321.5;
  camera.cy = 238.25;
  camera.k1 = -0.1;
  camera.cam_from_world.translation = Eigen::Vector3d(10, -20, 3000);
  return camera;
}

TEST(SilhouetteCache, ScaledCameraProjectsToTheCorrespondingPixel) {
  const Camera camera = TestCamera();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-600, 600);
  for (double scale : {1.0, 0.5, 0.25}) {
    const Camera scaled = CameraAtScale(camera, scale);
    EXPECT_EQ(scaled.width, static_cast<int>(std::lround(640 * scale)));
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d point(u(rng), u(rng), u(rng));
      const Eigen::Vector2d full = camera.Project<double>(point);
      const Eigen::Vector3d expected =
          DetectionAtScale(Eigen::Vector3d(full.x(), full.y(), 0.7), scale);
      EXPECT_LT((scaled.Project<double>(point) - expected.head<2>()).norm(), 1e-9);
      EXPECT_EQ(expected.z(), 0.7);
    }
  }
  // The top-left pixel's centre at scale 1/2 lies at the corner shared by four full pixels.
  EXPECT_DOUBLE_EQ(DetectionAtScale(Eigen::Vector3d(0.5, 0.5, 1), 0.5).x(), 0.0);
  EXPECT_THROW(CameraAtScale(camera, 0.0), Error);
  EXPECT_THROW(CameraAtScale(camera, 1.5), Error);
}

TEST(SilhouetteCache, MaskResamplesByArea) {
  const Camera scaled = CameraAtScale(TestCamera(), 0.25);
  cv::Mat mask = cv::Mat::zeros(480, 640, CV_8U);
  mask(cv::Rect(100, 40, 200, 120)).setTo(255);  // full 4x4 blocks from (25, 10), 50 x 30
  mask(cv::Rect(400, 300, 2, 3)).setTo(1);       // 6 of 16 pixels: dropped
  const cv::Mat small = MaskAtScale(mask, scaled);
  ASSERT_EQ(small.cols, 160);
  ASSERT_EQ(small.rows, 120);
  EXPECT_EQ(cv::countNonZero(small), 50 * 30);
  EXPECT_EQ(small.at<uchar>(10, 25), 255);
  EXPECT_EQ(small.at<uchar>(39, 74), 255);
  EXPECT_EQ(small.at<uchar>(9, 25), 0);
}

TEST(SilhouetteCache, HoldsEverySequenceMaskAtTheScaleAndNamesAMissingOne) {
  if (!std::filesystem::exists(testing::DdcPath("ddc.character")))
    GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const std::string dir = testing::TempDir("silhouette_cache");
  const Sequence sequence = Sequence::Open(testing::SynthesizeSmallDdcSequence(dir, 2));
  std::ostringstream progress;
  const std::vector<int>& frames = sequence.info().frames;
  const SilhouetteCache cache(sequence, frames, 0.25, progress);
  EXPECT_NE(progress.str().find("ETA"), std::string::npos);
  EXPECT_EQ(cache.NumFrames(), static_cast<int>(frames.size()));
  for (int f = 0; f < cache.NumFrames(); ++f) {
    for (int c = 0; c < 2; ++c) {
      const cv::Mat expected = MaskAtScale(sequence.ReadMask(c, frames[f]), cache.rig().cameras[c]);
      const cv::Mat got = cache.Mask(f, c);
      ASSERT_EQ(got.size(), expected.size());
      EXPECT_EQ(cv::countNonZero(got != expected), 0);
      EXPECT_GT(cv::countNonZero(got), 100);
    }
  }
  std::filesystem::remove(sequence.MaskPath(1, frames[2]));
  try {
    SilhouetteCache broken(sequence, frames, 0.25, progress);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(sequence.MaskPath(1, frames[2])), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace deepcap
