#include "io/sequence_import.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/text_file.h"
#include "io/easymocap_folder.h"
#include "io/opencv_cameras.h"
#include "io/openpose.h"
#include "io/sequence.h"
#include "test_data.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kWidth = 64, kHeight = 48;

Rig ThreeCameras() {
  Rig rig;
  for (int c = 0; c < 3; ++c) {
    Camera camera;
    camera.name = "0" + std::to_string(c + 1);
    camera.width = kWidth;
    camera.height = kHeight;
    camera.fx = camera.fy = 80 + c;
    camera.cx = 31.5;
    camera.cy = 23.5;
    camera.SetDistortionCoefficients({-0.2, 0.05, 0.01 * c, -0.002, 0.1});
    camera.cam_from_world.rotation = Eigen::AngleAxisd(0.4 * c, Eigen::Vector3d::UnitY()).matrix();
    camera.cam_from_world.translation = Eigen::Vector3d(10.0 * c, -20, 3000.125);
    rig.cameras.push_back(camera);
  }
  return rig;
}

PersonKeypoints Person(int camera, int frame) {
  PersonKeypoints person;
  for (int k = 0; k < kBody25Count; ++k)
    person.keypoints.emplace_back(k + 0.25 * camera, frame + 0.5, 0.5 + 0.01 * k);
  return person;
}

cv::Mat Image(int camera, int frame) {
  return cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(10 * camera, 3 * frame, 200));
}

cv::Mat Mask(int camera, int frame) {
  cv::Mat mask = cv::Mat::zeros(kHeight, kWidth, CV_8U);
  mask(cv::Rect(10 + camera, 5 + frame % 7, 20, 30)).setTo(200);  // >= 128: foreground
  return mask;
}

std::string FramePath(const std::string& root, const std::string& folder, const std::string& cam,
                      int frame, const std::string& suffix) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d", frame);
  fs::create_directories(fs::path(root) / folder / cam);
  return (fs::path(root) / folder / cam / (name + suffix)).string();
}

// An EasyMocap folder: cameras 01-03, frames 800-804; camera 03 lacks frame 804; camera 02's
// images are PNG; camera 02's keypoints are EasyMocap annots; camera 01 has no keypoints for 801.
std::string WriteFootage(const std::string& root) {
  const Rig rig = ThreeCameras();
  for (int c = 0; c < 3; ++c) {
    const std::string& cam = rig.cameras[c].name;
    for (int frame = 800; frame < 805; ++frame) {
      if (c == 2 && frame == 804) continue;
      cv::imwrite(FramePath(root, "images", cam, frame, c == 1 ? ".png" : ".jpg"), Image(c, frame));
      cv::imwrite(FramePath(root, "masks", cam, frame, ".png"), Mask(c, frame));
      if (c == 0 && frame == 801) continue;
      if (c == 1) {
        nlohmann::json rows = nlohmann::json::array();
        for (const Eigen::Vector3d& k : Person(c, frame).keypoints)
          rows.push_back({k[0], k[1], k[2]});
        const nlohmann::json annots = {
            {"filename", "x.jpg"},
            {"annots", {{{"personID", 0}, {"bbox", {0, 0, 1, 1, 1}}, {"keypoints", rows}}}}};
        std::ofstream(FramePath(root, "annots", cam, frame, ".json")) << annots.dump();
      } else {
        WriteOpenPoseJson(FramePath(root, "annots", cam, frame, "_keypoints.json"),
                          {Person(c, frame)});
      }
    }
  }
  std::ofstream(root + "/images/01/notes.txt") << "not a frame";
  std::ofstream(root + "/images/01/cover.jpg") << "no number";
  WriteOpenCvCameras(root + "/intri.yml", root + "/extri.yml", rig);
  std::ofstream(root + "/character.character") << "stands in: import only checks it exists";
  return root;
}

SequenceImportOptions Options(const std::string& root, const std::string& out) {
  SequenceImportOptions options;
  options.images = root + "/images";
  options.keypoints = root + "/annots";
  options.masks = root + "/masks";
  options.calibration = {root + "/intri.yml", root + "/extri.yml"};
  options.character = root + "/character.character";
  options.out = out;
  return options;
}

TEST(SequenceImport, BuildsTheLayoutFromAnEasyMocapFolder) {
  const std::string dir = testing::TempDir("import_easymocap");
  const std::string root = WriteFootage(dir + "/footage");
  const SequenceImportReport report = ImportSequence(Options(root, dir + "/seq"));
  EXPECT_EQ(report.cameras, (std::vector<std::string>{"01", "02", "03"}));
  EXPECT_EQ(report.frames, (std::vector<int>{800, 801, 802, 803}));
  EXPECT_EQ(report.incomplete_frames, std::vector<int>{804});
  EXPECT_EQ(report.detections.at("01"), 3);
  EXPECT_EQ(report.detections.at("02"), 4);
  EXPECT_EQ(report.masks.at("03"), 4);
  EXPECT_EQ(report.frames_without_detections, 1);
  std::vector<std::string> unusable;
  for (const UnusableFile& u : report.unusable) unusable.push_back(fs::path(u.path).filename());
  std::sort(unusable.begin(), unusable.end());
  EXPECT_EQ(unusable, (std::vector<std::string>{"cover.jpg", "notes.txt"}));

  const Sequence sequence = Sequence::Open(dir + "/seq");
  EXPECT_EQ(sequence.info().frames, report.frames);
  EXPECT_EQ(sequence.info().fps, 25.0);
  EXPECT_EQ(fs::path(sequence.CharacterPath()).lexically_normal(),
            fs::path(root + "/character.character").lexically_normal());
  const Rig rig = ThreeCameras();
  const LandmarkSet landmarks = [] {
    LandmarkSet set;
    Landmark nose;
    nose.name = "nose";
    nose.openpose_index = 0;
    Landmark ankle = nose;
    ankle.name = "ankle";
    ankle.openpose_index = 11;
    set.landmarks = {nose, ankle};
    return set;
  }();
  for (int c = 0; c < 3; ++c) {
    const Camera& camera = sequence.rig().cameras[c];
    EXPECT_EQ(camera.name, rig.cameras[c].name);
    // Through YAML and the Skeletool writer, projections agree to 1e-9 px.
    const Eigen::Vector3d point(120, -340, 200);
    EXPECT_LT((camera.Project(point) - rig.cameras[c].Project(point)).norm(), 1e-9);
    for (int frame : report.frames) {
      SCOPED_TRACE("camera " + camera.name + " frame " + std::to_string(frame));
      const cv::Mat image = sequence.ReadImage(c, frame);
      EXPECT_LT(cv::norm(image, Image(c, frame), cv::NORM_INF), 3);  // JPEG
      EXPECT_EQ(cv::countNonZero(sequence.ReadMask(c, frame) != (Mask(c, frame) >= 128)), 0);
      const std::vector<Eigen::Vector3d> detections =
          sequence.ReadLandmarkDetections(c, frame, landmarks);
      if (c == 0 && frame == 801) {
        EXPECT_EQ(detections[0], Eigen::Vector3d::Zero());
      } else {
        EXPECT_EQ(detections[0], Person(c, frame).keypoints[0]);
        EXPECT_EQ(detections[1], Person(c, frame).keypoints[11]);
      }
    }
  }
  // JPEGs are linked, PNGs re-encoded.
  EXPECT_TRUE(fs::is_symlink(sequence.ImagePath(0, 800)));
  EXPECT_FALSE(fs::is_symlink(sequence.ImagePath(1, 800)));
  EXPECT_TRUE(fs::exists(dir + "/seq/import_report.json"));
}

TEST(SequenceImport, SelectsFramesAndCamerasByName) {
  const std::string dir = testing::TempDir("import_select");
  const std::string root = WriteFootage(dir + "/footage");
  SequenceImportOptions options = Options(root, dir + "/seq");
  options.frames = "801:804:2";
  options.cameras = {"03", "01"};
  options.copy_images = true;
  options.fps = 50;
  const SequenceImportReport report = ImportSequence(options);
  EXPECT_EQ(report.cameras, (std::vector<std::string>{"01", "03"}));  // calibration order
  EXPECT_EQ(report.frames, (std::vector<int>{801, 803}));
  const Sequence sequence = Sequence::Open(dir + "/seq");
  EXPECT_EQ(sequence.info().fps, 50.0);
  EXPECT_FALSE(fs::is_symlink(sequence.ImagePath(0, 801)));
  options.frames = "0:20";
  options.out = dir + "/seq2";
  try {
    ImportSequence(options);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the frame numbers are 800..803, 4 frames"));
  }
  EXPECT_FALSE(fs::exists(dir + "/seq2/sequence.json"));
}

TEST(SequenceImport, BadInputIsNamed) {
  const std::string dir = testing::TempDir("import_bad");
  const std::string root = WriteFootage(dir + "/footage");
  const auto error_of = [](const SequenceImportOptions& options) {
    try {
      ImportSequence(options);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SequenceImportOptions options = Options(root, dir + "/seq");
  options.character = root + "/absent.character";
  EXPECT_THAT(error_of(options), HasSubstr("--character"));
  options = Options(root, dir + "/seq");
  options.calibration = {root + "/intri.yml"};
  EXPECT_THAT(error_of(options), HasSubstr("--calibration"));
  options = Options(root, dir + "/seq");
  options.cameras = {"07"};
  EXPECT_THAT(error_of(options), HasSubstr("--cameras: '07' is not in the calibration"));
  // An image of another size than its calibration.
  cv::imwrite(root + "/images/03/000802.jpg", cv::Mat::zeros(10, 10, CV_8UC3));
  options = Options(root, dir + "/seq");
  options.frames = "802";
  EXPECT_THAT(error_of(options), HasSubstr(root + "/images/03/000802.jpg: expected 64x48 pixels"));
  // A broken keypoints file is listed as unusable, and its frame has no detection.
  std::ofstream(root + "/annots/03/000800_keypoints.json") << "{\"people\": [";
  options = Options(root, dir + "/seq3");
  options.frames = "800";
  const SequenceImportReport report = ImportSequence(options);
  ASSERT_EQ(report.unusable.size(), 3u);
  EXPECT_THAT(report.unusable.back().path, HasSubstr("03/000800_keypoints.json"));
  EXPECT_EQ(report.frames_without_detections, 1);
}

TEST(SequenceImport, EasyMocapFolderRoundTrip) {
  const std::string dir = testing::TempDir("import_round_trip");
  const std::string root = WriteFootage(dir + "/footage");
  const SequenceImportReport first = ImportSequence(Options(root, dir + "/seq"));
  const Sequence sequence = Sequence::Open(dir + "/seq");
  EasyMocapFolderOptions folder_options;
  folder_options.masks = true;
  WriteEasyMocapFolder(sequence, dir + "/again", folder_options);
  SequenceImportOptions options = Options(dir + "/again", dir + "/seq2");
  options.keypoints = dir + "/again/openpose";
  options.masks = dir + "/again/mask";
  options.character = root + "/character.character";
  const SequenceImportReport second = ImportSequence(options);
  EXPECT_EQ(second.frames, first.frames);
  EXPECT_EQ(second.cameras, first.cameras);
  const Sequence again = Sequence::Open(dir + "/seq2");
  for (int c = 0; c < 3; ++c) {
    for (int frame : first.frames) {
      EXPECT_EQ(ReadFileToString(again.KeypointsPath(c, frame)),
                ReadFileToString(sequence.KeypointsPath(c, frame)));
      EXPECT_EQ(cv::norm(again.ReadImage(c, frame), sequence.ReadImage(c, frame), cv::NORM_INF), 0);
      EXPECT_EQ(cv::countNonZero(again.ReadMask(c, frame) != sequence.ReadMask(c, frame)), 0);
    }
  }
}

}  // namespace
}  // namespace deepcap
