#include "io/frame_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "test_data.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

TEST(FrameFiles, FrameNumberIsTheLastRunOfDigitsInTheStem) {
  EXPECT_EQ(FrameNumberFromFileName("000800.jpg"), 800);
  EXPECT_EQ(FrameNumberFromFileName("/a/b7/000800_keypoints.json"), 800);
  EXPECT_EQ(FrameNumberFromFileName("cam01_000012.png"), 12);
  EXPECT_EQ(FrameNumberFromFileName("frame5.tar.gz"), 5);
  EXPECT_EQ(FrameNumberFromFileName("cover.jpg"), -1);
  EXPECT_EQ(FrameNumberFromFileName("1234567890.jpg"), -1);  // beyond int
}

TEST(FrameFiles, ScansCameraFoldersAndNamesWhatItCannotUse) {
  const std::string dir = testing::TempDir("frame_files");
  fs::create_directories(dir + "/01");
  fs::create_directories(dir + "/02/sub");
  for (const char* name : {"01/000001.jpg", "01/000002.JPG", "01/1.png", "01/readme.txt",
                           "02/000005.jpg", "loose.jpg"})
    std::ofstream(dir + "/" + name) << "x";
  std::vector<UnusableFile> unusable;
  const auto cameras = ScanCameraFolders(dir, {".jpg", ".png"}, &unusable);
  ASSERT_EQ(cameras.size(), 2u);
  const CameraFrameFiles& one = cameras.at("01");
  EXPECT_EQ(one.by_frame.size(), 2u);
  EXPECT_EQ(fs::path(one.by_frame.at(1)).filename(), "000001.jpg");  // sorted: 000001 before 1
  EXPECT_EQ(fs::path(one.by_frame.at(2)).filename(), "000002.JPG");
  ASSERT_EQ(one.unusable.size(), 2u);
  EXPECT_EQ(fs::path(one.unusable[0].path).filename(), "1.png");
  EXPECT_NE(one.unusable[0].reason.find("also in"), std::string::npos);
  EXPECT_NE(one.unusable[1].reason.find("expected a name ending in .jpg, .png"), std::string::npos);
  EXPECT_EQ(cameras.at("02").unusable.size(), 1u);  // the sub-folder
  ASSERT_EQ(unusable.size(), 1u);
  EXPECT_EQ(fs::path(unusable[0].path).filename(), "loose.jpg");
  EXPECT_THROW(ScanCameraFolders(dir + "/absent", {".jpg"}, &unusable), Error);
}

}  // namespace
}  // namespace deepcap
