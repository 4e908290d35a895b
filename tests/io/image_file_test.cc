#include "io/image_file.h"

#include <gtest/gtest.h>

#include <filesystem>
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

}  // namespace
}  // namespace deepcap
