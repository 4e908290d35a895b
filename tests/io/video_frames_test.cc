#include "io/video_frames.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "core/error.h"
#include "test_data.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

cv::Mat Frame(int i) { return cv::Mat(48, 64, CV_8UC3, cv::Scalar(20 * i, 100, 255 - 20 * i)); }

TEST(VideoFrames, ExtractsEveryFrameAndResumes) {
  const std::string dir = testing::TempDir("video_frames");
  const std::string video = dir + "/01.avi";
  {
    // Motion JPEG in AVI: OpenCV's own writer, no codec library needed.
    cv::VideoWriter writer(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0,
                           cv::Size(64, 48));
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 6; ++i) writer.write(Frame(i));
  }
  std::ostringstream progress;
  const VideoFramesResult result = ExtractVideoFrames(video, dir + "/out", 100, &progress);
  EXPECT_EQ(result.frames, 6);
  EXPECT_EQ(result.written, 6);
  EXPECT_NEAR(result.fps, 30.0, 1e-6);
  EXPECT_EQ(result.width, 64);
  for (int i = 0; i < 6; ++i) {
    const cv::Mat read =
        cv::imread(dir + "/out/0001" + std::to_string(i / 10) + std::to_string(i % 10) + ".jpg");
    ASSERT_FALSE(read.empty()) << i;
    EXPECT_LT(cv::norm(read, Frame(i), cv::NORM_INF), 12) << i;  // two JPEG encodings
  }
  EXPECT_NE(progress.str().find("01.avi: 6/6 frames in "), std::string::npos) << progress.str();
  EXPECT_EQ(ExtractVideoFrames(video, dir + "/out", 100).written, 0);  // resumed: nothing to do
}

TEST(VideoFrames, BadFilesAreNamed) {
  const std::string dir = testing::TempDir("video_frames_bad");
  EXPECT_THROW(ExtractVideoFrames(dir + "/absent.mp4", dir + "/out"), Error);
  std::ofstream(dir + "/junk.mp4") << "not a video";
  try {
    ExtractVideoFrames(dir + "/junk.mp4", dir + "/out");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/junk.mp4"), std::string::npos);
  }
}

}  // namespace
}  // namespace deepcap
