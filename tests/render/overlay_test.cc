// The result pictures on a small synthetic DDC sequence: the true mesh over its own frames must
// tint the person's pixels and leave the background as it is; render's PNGs and MP4 hold them.
#include "render/overlay.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "core/error.h"
#include "io/character_io.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "render/result_video.h"
#include "small_ddc_recipe.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

// The small DDC sequence (3 cameras), synthesised on first use; its folder holds the outputs.
const std::string& Dir() {
  static const std::string dir = [] {
    const std::string d = testing::TempDir("overlay");
    testing::SynthesizeSmallDdcSequence(d, 3);
    return d;
  }();
  return dir;
}
std::string SequenceDir() { return Dir() + "/seq"; }

// Where the overlay must differ from the image (inside the true mask, eroded) and must not
// (outside it, dilated).
void ExpectTintedExactlyOnThePerson(const cv::Mat& overlay, const cv::Mat& image,
                                    const cv::Mat& mask) {
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7));
  cv::Mat inside, outside;
  cv::erode(mask, inside, kernel);
  cv::dilate(mask, outside, kernel);
  cv::bitwise_not(outside, outside);
  ASSERT_GT(cv::countNonZero(inside), 500);
  cv::Mat difference;
  cv::absdiff(overlay, image, difference);
  cv::cvtColor(difference, difference, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(difference & outside), 0);
  // Nearly every person pixel changes (a blended pixel can equal the image's by chance).
  EXPECT_GT(cv::countNonZero(difference & inside), 0.95 * cv::countNonZero(inside));
}

TEST(Overlay, MeshTintsThePersonAndLeavesTheBackground) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const deepcap::Sequence sequence = deepcap::Sequence::Open(SequenceDir());
  const Character character = LoadCharacter(sequence.CharacterPath());
  const MeshSequence truth = sequence.ReadGroundTruthMeshes();
  MeshOverlay overlay;
  for (int c = 0; c < 2; ++c) {
    const cv::Mat image = sequence.ReadImage(c, truth.frame_ids[0]);
    const cv::Mat drawn =
        overlay.Draw(sequence.rig().cameras[c], character.mesh, truth.frames[0], image);
    ExpectTintedExactlyOnThePerson(drawn, image, sequence.ReadMask(c, truth.frame_ids[0]));
  }
  EXPECT_THROW(overlay.Draw(sequence.rig().cameras[0], character.mesh, truth.frames[0],
                            cv::Mat(4, 4, CV_8UC3)),
               Error);
  const cv::Mat side = SideBySide({cv::Mat(100, 50, CV_8UC3), cv::Mat(200, 300, CV_8UC3)}, 100);
  EXPECT_EQ(side.size(), cv::Size(50 + 150, 100));
}

TEST(Overlay, RenderWritesPngFramesAndAVideo) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const deepcap::Sequence sequence = deepcap::Sequence::Open(SequenceDir());
  const Camera& camera = sequence.rig().cameras[1];
  ResultVideoOptions options;
  options.dataset = SequenceDir();
  options.prediction = SequenceDir() + "/gt";
  options.camera = camera.name;
  options.height = camera.height;  // panels at their own scale
  options.out = Dir() + "/frames";
  std::ostringstream progress;
  const ResultVideoSummary png = RenderResultVideo(options, progress);
  EXPECT_EQ(png.frames, 4);
  EXPECT_FALSE(png.video);
  EXPECT_FALSE(png.side_camera.empty());
  EXPECT_NE(png.side_camera, camera.name);
  const cv::Mat frame = cv::imread(Dir() + "/frames/000041.png");
  ASSERT_EQ(frame.rows, camera.height);
  ASSERT_EQ(frame.cols, 2 * camera.width);  // the test rig's cameras share one size
  ExpectTintedExactlyOnThePerson(frame(cv::Rect(0, 0, camera.width, camera.height)),
                                 sequence.ReadImage(1, 41), sequence.ReadMask(1, 41));

  options.out = Dir() + "/result.mp4";
  options.side_camera = "none";
  options.frames = "41:43";  // by frame number: the sequence holds 40..43
  const ResultVideoSummary video = RenderResultVideo(options, progress);
  EXPECT_EQ(video.frames, 2);
  if (video.video) {
    cv::VideoCapture in(video.destination);
    ASSERT_TRUE(in.isOpened());
    EXPECT_EQ(static_cast<int>(in.get(cv::CAP_PROP_FRAME_COUNT)), 2);
    EXPECT_EQ(static_cast<int>(in.get(cv::CAP_PROP_FRAME_WIDTH)), camera.width + camera.width % 2);
    cv::Mat first;
    ASSERT_TRUE(in.read(first));
    EXPECT_EQ(first.rows, camera.height + camera.height % 2);
  } else {  // no codec here: PNGs in the folder named like the video
    EXPECT_TRUE(fs::exists(Dir() + "/result/000042.png"));
  }
  for (const auto& entry : fs::directory_iterator(Dir()))  // no temporary left behind
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();

  options.prediction = Dir();  // no meshes.meshes
  EXPECT_THROW(RenderResultVideo(options, progress), Error);
  options.prediction = SequenceDir() + "/gt";
  options.camera = "nope";
  EXPECT_THROW(RenderResultVideo(options, progress), Error);
}

}  // namespace
}  // namespace deepcap
