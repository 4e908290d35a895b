#include "io/image_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "test_data.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

TEST(ImageFile, WritesByExtensionAndLeavesNothingOnFailure) {
  const std::string dir = testing::TempDir("image_file");
  const cv::Mat image(8, 6, CV_8UC3, cv::Scalar(10, 20, 30));
  WriteImageAtomically(dir + "/a.png", image);
  EXPECT_EQ(cv::norm(cv::imread(dir + "/a.png"), image, cv::NORM_INF), 0);
  WriteImageAtomically(dir + "/b.jpg", image, {cv::IMWRITE_JPEG_QUALITY, 95});
  EXPECT_FALSE(cv::imread(dir + "/b.jpg").empty());
  EXPECT_THROW(WriteImageAtomically(dir + "/c.unknown_format", image), Error);
  EXPECT_THROW(WriteImageAtomically(dir + "/absent/d.png", image), Error);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 2);  // a.png and b.jpg, no temporary
}

// Mutation check: a header claiming a 100000 x 100000 image made OpenCV throw a cv::Exception
// ("validateInputImageSize") that reached the user without the file's name.
TEST(ImageFile, ReadErrorsNameTheFile) {
  const std::string dir = testing::TempDir("image_file_read");
  const cv::Mat image(8, 6, CV_8UC3, cv::Scalar(10, 20, 30));
  WriteImageAtomically(dir + "/a.png", image);
  EXPECT_EQ(cv::norm(ReadImageFile(dir + "/a.png", cv::IMREAD_COLOR), image, cv::NORM_INF), 0);
  EXPECT_EQ(ReadImageFile(dir + "/a.png", cv::IMREAD_GRAYSCALE).channels(), 1);
  std::ofstream(dir + "/huge.png") << "P5\n100000 100000\n255\n";
  try {
    ReadImageFile(dir + "/huge.png", cv::IMREAD_COLOR, "a mask image");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(dir + "/huge.png: expected a mask image OpenCV can "
                                                     "read, found an error: "));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  std::ofstream(dir + "/text.png") << "not an image";
  try {
    ReadImageFile(dir + "/text.png", cv::IMREAD_COLOR);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/text.png: expected an image OpenCV can read");
  }
}

}  // namespace
}  // namespace deepcap
