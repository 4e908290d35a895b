#include "io/sequence.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/text_file.h"
#include "io/openpose.h"
#include "io/skeletool_calibration.h"
#include "io/skeletool_motion.h"
#include "model/studio_rig.h"
#include "test_data.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

SequenceInfo TwoCameraInfo() {
  SequenceInfo info;
  info.character = "../characters/person.character";
  info.fps = 25;
  info.frames = {3, 4};
  info.cameras = {"cam00", "cam01"};
  info.seed = 42;
  return info;
}

// A small two-camera rig (64 x 48 pixels, so images are cheap).
Rig SmallRig() {
  StudioRigOptions options;
  options.num_cameras = 2;
  options.width = 64;
  options.height = 48;
  options.fx = options.fy = 72.5;
  options.k1 = -0.05;
  return MakeStudioRig(options);
}

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

std::string InfoErrorOf(const std::string& contents) {
  return ErrorOf([&] { ParseSequenceInfo("seq/sequence.json", contents); });
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A mask with a rectangle whose corner depends on camera and frame, so mix-ups show.
cv::Mat TestMask(int camera, int frame, const Camera& c) {
  cv::Mat mask(c.height, c.width, CV_8U, cv::Scalar(0));
  mask(cv::Rect(5 + camera, 3 + frame, 20, 30)).setTo(255);
  return mask;
}

// A person whose keypoint k is at (10 k + camera, 100 + frame + k), confidence (k + 1) / 26.
PersonKeypoints TestPerson(int camera, int frame, int id) {
  PersonKeypoints person;
  person.person_id = id;
  for (int k = 0; k < kBody25Count; ++k)
    person.keypoints.emplace_back(10.0 * k + camera + 0.25, 100.0 + frame + k, (k + 1) / 26.0);
  return person;
}

LandmarkSet TestLandmarks() {
  LandmarkSet set;
  for (const auto& [name, index] :
       std::vector<std::pair<std::string, int>>{{"neck", 1}, {"head_top", -1}, {"l_ankle", 14}}) {
    Landmark landmark;
    landmark.name = name;
    landmark.joint = 0;
    landmark.openpose_index = index;
    set.landmarks.push_back(landmark);
  }
  return set;
}

// Writes a complete two-camera, two-frame sequence with ground truth into `dir`.
void WriteTinySequence(const std::string& dir) {
  const SequenceInfo info = TwoCameraInfo();
  const Rig rig = SmallRig();
  CreateSequenceLayout(dir, info, rig, /*with_ground_truth=*/true);
  for (int c = 0; c < 2; ++c) {
    for (int frame : info.frames) {
      const std::string name = info.cameras[c];
      ASSERT_TRUE(cv::imwrite(sequence_layout::MaskPath(dir, name, frame),
                              TestMask(c, frame, rig.cameras[c])));
      cv::Mat image(rig.cameras[c].height, rig.cameras[c].width, CV_8UC3, cv::Scalar(10, 20, 30));
      ASSERT_TRUE(cv::imwrite(sequence_layout::ImagePath(dir, name, frame), image));
      WriteOpenPoseJson(sequence_layout::KeypointsPath(dir, name, frame),
                        {TestPerson(c, frame, 0), TestPerson(c + 50, frame, 7)});
    }
  }
  Motion motion;
  motion.frame_ids = info.frames;
  motion.frames = {Eigen::VectorXd::Constant(3, 0.5), Eigen::VectorXd::Constant(3, -0.25)};
  WriteSkeletoolMotion(sequence_layout::GroundTruthMotionPath(dir), motion);
  FramePoints points;
  points[3] = {{"neck", Eigen::Vector3d(1, 2, 3)}};
  points[4] = {{"neck", Eigen::Vector3d(4, 5, 6.5)}};
  WriteFramePoints(sequence_layout::GroundTruthLandmarksPath(dir), points);
  DeformationSequence deformation;
  deformation.num_nodes = 1;
  deformation.frames[3] = {Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(1, 2, 3)};
  WriteDeformation(sequence_layout::GroundTruthDeformationPath(dir), deformation);
  MeshSequence meshes;
  meshes.frame_ids = {3};
  meshes.frames = {{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)}};
  WriteSkeletoolMeshes(sequence_layout::GroundTruthMeshesPath(dir), meshes);
}

TEST(SequenceInfoTest, RoundTripIsExact) {
  SequenceInfo info = TwoCameraInfo();
  info.landmarks = "/abs/landmarks.json";
  info.graph = "graph.json";
  info.fps = 29.97;
  info.frames = {0, 7, 2, 100000};
  info.seed = 1234567890123;
  info.recipe = {{"motion", "walk"}, {"noise_px", 1.5}, {"cameras", {1, 2}}};
  const std::string path = testing::TempDir("sequence_info") + "/sequence.json";
  WriteSequenceInfo(path, info);
  const SequenceInfo read = ReadSequenceInfo(path);
  EXPECT_EQ(read.character, info.character);
  EXPECT_EQ(read.landmarks, info.landmarks);
  EXPECT_EQ(read.graph, info.graph);
  EXPECT_EQ(read.fps, info.fps);
  EXPECT_EQ(read.frames, info.frames);
  EXPECT_EQ(read.cameras, info.cameras);
  EXPECT_EQ(read.units, "mm");
  EXPECT_EQ(read.recipe, info.recipe);
  EXPECT_EQ(read.seed, info.seed);
  const std::string text = ReadFileToString(path);
  EXPECT_THAT(text, HasSubstr("\"format\": \"deepcap sequence v1\""));
  EXPECT_LT(text.find("\"format\""), text.find("\"character\""));  // documented key order

  // Null landmarks and recipe survive as null.
  WriteSequenceInfo(path, TwoCameraInfo());
  const SequenceInfo plain = ReadSequenceInfo(path);
  EXPECT_EQ(plain.landmarks, "");
  EXPECT_EQ(plain.graph, "");
  EXPECT_TRUE(plain.recipe.is_null());
  EXPECT_THAT(ReadFileToString(path), HasSubstr("\"landmarks\": null"));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(path).parent_path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);  // no temporary left behind
}

TEST(SequenceInfoTest, MinimalFileTakesDefaults) {
  const SequenceInfo info =
      ParseSequenceInfo("s.json",
                        R"({"format": "deepcap sequence v1", "character": "c.character", "fps": 50,
          "frames": [], "cameras": ["a"]})");
  EXPECT_EQ(info.landmarks, "");
  EXPECT_EQ(info.fps, 50);
  EXPECT_TRUE(info.frames.empty());
  EXPECT_EQ(info.units, "mm");
  EXPECT_EQ(info.seed, 0);
  EXPECT_TRUE(info.recipe.is_null());
}

TEST(SequenceInfoTest, BadInputIsNamed) {
  const std::string head = R"({"format": "deepcap sequence v1", "character": "c.character", )";
  const std::string good_tail = R"("fps": 25, "frames": [0, 1], "cameras": ["a", "b"]})";
  EXPECT_EQ(InfoErrorOf(head + good_tail), "no error");
  EXPECT_THAT(InfoErrorOf(R"({"format": "deepcap sequence v2", "character": "c"})"),
              HasSubstr("seq/sequence.json: expected \"format\": \"deepcap sequence v1\", found "
                        "\"deepcap sequence v2\""));
  EXPECT_THAT(InfoErrorOf(R"({"character": "c"})"),
              HasSubstr("seq/sequence.json: expected \"format\""));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": 25, "frames": [0, 1.5], "cameras": ["a"]})"),
              HasSubstr("seq/sequence.json: \"frames\"[1]: expected an integer, found 1.5"));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": 25, "frames": [0, "1"], "cameras": ["a"]})"),
              HasSubstr("seq/sequence.json: \"frames\"[1]: expected an integer, found \"1\""));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": 25, "frames": 3, "cameras": ["a"]})"),
              HasSubstr("seq/sequence.json: expected \"frames\": [frame numbers]"));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": 25, "frames": [1, 1], "cameras": ["a"]})"),
              HasSubstr("\"frames\"[1]: expected distinct frame numbers"));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": 25, "frames": [-1], "cameras": ["a"]})"),
              HasSubstr("\"frames\"[0]: expected a non-negative frame number"));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": 25, "frames": [], "cameras": ["a", "a"]})"),
              HasSubstr("seq/sequence.json: \"cameras\"[1]: expected distinct camera names"));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": 25, "frames": [], "cameras": ["a/b"]})"),
              HasSubstr("\"cameras\"[0]: expected a camera name usable as a folder name"));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": 25, "frames": [], "cameras": [3]})"),
              HasSubstr("\"cameras\"[0]: expected a string, found 3"));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": 25, "frames": [], "cameras": []})"),
              HasSubstr("expected \"cameras\": at least one name"));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": 0, "frames": [], "cameras": ["a"]})"),
              HasSubstr("seq/sequence.json: expected \"fps\": a positive number"));
  EXPECT_THAT(InfoErrorOf(head + R"("fps": "25", "frames": [], "cameras": ["a"]})"),
              HasSubstr("expected \"fps\": a number"));
  EXPECT_THAT(InfoErrorOf(head + R"("units": "m", )" + good_tail),
              HasSubstr("expected \"units\": \"mm\", found \"m\""));
  EXPECT_THAT(InfoErrorOf(head + R"("seed": 1.5, )" + good_tail),
              HasSubstr("expected \"seed\": an integer"));
  EXPECT_THAT(InfoErrorOf(head + R"("recipe": [1], )" + good_tail),
              HasSubstr("expected \"recipe\": an object or null"));
  EXPECT_THAT(InfoErrorOf(head + R"("landmarks": 3, )" + good_tail),
              HasSubstr("expected \"landmarks\": a string or null"));
  EXPECT_THAT(InfoErrorOf(R"({"format": "deepcap sequence v1", )" + good_tail),
              HasSubstr("expected \"character\": a string"));
  EXPECT_THAT(InfoErrorOf("{\"format\":\n\"deepcap sequence v1\",\n\"fps\": 25,,}"),
              HasSubstr("seq/sequence.json:3: expected valid JSON"));
  EXPECT_THAT(ErrorOf([] { ReadSequenceInfo("/nonexistent/seq/sequence.json"); }),
              HasSubstr("/nonexistent/seq/sequence.json: expected a sequence description"));

  // The writer refuses what the reader would refuse, and writes nothing.
  const std::string dir = testing::TempDir("sequence_info_bad");
  SequenceInfo info = TwoCameraInfo();
  info.frames = {1, 1};
  EXPECT_THAT(ErrorOf([&] { WriteSequenceInfo(dir + "/sequence.json", info); }),
              HasSubstr(dir + "/sequence.json: \"frames\"[1]: expected distinct frame numbers"));
  EXPECT_FALSE(fs::exists(dir + "/sequence.json"));
}

// Issue 15: a 100 000-deep array under "frames", "cameras", "character" or "units" overflowed the
// stack (SIGSEGV) in nlohmann's dump() while the "found" text was built; long or binary values
// made messages of hundreds of KB with raw bytes.
TEST(SequenceInfoTest, DeepLongAndBinaryValuesGiveShortOneLineErrors) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string head = R"({"format": "deepcap sequence v1", )";
  const std::string tail = R"("character": "c", "fps": 25, "frames": [0], "cameras": ["a"]})";
  for (const char* key : {"frames", "cameras", "character", "units"}) {
    const std::string message = InfoErrorOf(head + "\n\"" + key + "\": " + deep + ", " + tail);
    EXPECT_THAT(message, HasSubstr("seq/sequence.json:2: expected JSON nested at most 100 deep, "
                                   "found '[ at depth 101'"))
        << key;
    EXPECT_LT(message.size(), 200u) << key;
  }
  std::string many = "[1";
  for (int i = 0; i < 200000; ++i) many += ",1";
  many += "]";
  const std::string long_units = "\"" + std::string(800000, 'm') + "\"";
  const std::string binary = "\"\\u0001\\u00ff\xc3\xa9\\n\"";
  for (const std::string& units : {many, long_units, binary}) {
    const std::string message =
        InfoErrorOf(head + tail.substr(0, tail.size() - 1) + R"(, "units": )" + units + "}");
    EXPECT_THAT(message, HasSubstr("seq/sequence.json: expected \"units\": \"mm\", found "));
    EXPECT_LT(message.size(), 200u);
    for (char c : message) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << message;
  }
  EXPECT_THAT(InfoErrorOf(head + tail.substr(0, tail.size() - 1) + R"(, "units": )" + binary + "}"),
              HasSubstr("found \"\\u0001\\u00ff\\u00e9\\n\""));
  // A number beyond the double range names the file and the line (nlohmann alone names neither).
  EXPECT_THAT(InfoErrorOf(head + "\n\"fps\": 1e309, " + tail.substr(tail.find("\"frames"))),
              HasSubstr("seq/sequence.json:2: expected valid JSON (number overflow parsing "
                        "'1e309')"));
}

TEST(SequenceTest, TinySyntheticSequenceRoundTrip) {
  const std::string dir = testing::TempDir("sequence_tiny");
  WriteTinySequence(dir);
  const Rig rig = SmallRig();
  const Sequence sequence = Sequence::Open(dir);
  EXPECT_EQ(sequence.info().frames, std::vector<int>({3, 4}));
  EXPECT_EQ(sequence.info().seed, 42);
  ASSERT_EQ(sequence.NumCameras(), 2);
  for (int c = 0; c < 2; ++c) {
    const Camera& read = sequence.rig().cameras[c];
    const Camera& written = rig.cameras[c];
    EXPECT_EQ(read.name, written.name);
    EXPECT_EQ(read.width, written.width);
    EXPECT_EQ(read.height, written.height);
    EXPECT_EQ(read.K(), written.K());
    EXPECT_EQ(read.k1, written.k1);
    EXPECT_EQ(read.cam_from_world.rotation, written.cam_from_world.rotation);
    EXPECT_EQ(read.cam_from_world.translation, written.cam_from_world.translation);
  }
  EXPECT_EQ(sequence.ImagePath(1, 4), dir + "/images/cam01/000004.jpg");
  EXPECT_EQ(sequence.MaskPath(0, 3), dir + "/masks/cam00/000003.png");
  EXPECT_EQ(sequence.KeypointsPath(1, 3), dir + "/keypoints/cam01/000003_keypoints.json");
  EXPECT_EQ(sequence.CharacterPath(), dir + "/../characters/person.character");
  EXPECT_EQ(sequence.LandmarksPath(), "");

  const LandmarkSet landmarks = TestLandmarks();
  for (int c = 0; c < 2; ++c) {
    for (int frame : {3, 4}) {
      SCOPED_TRACE("camera " + std::to_string(c) + " frame " + std::to_string(frame));
      const cv::Mat mask = sequence.ReadMask(c, frame);
      ASSERT_EQ(mask.type(), CV_8U);
      EXPECT_EQ(cv::countNonZero(mask != TestMask(c, frame, rig.cameras[c])), 0);
      const cv::Mat image = sequence.ReadImage(c, frame);
      EXPECT_EQ(image.type(), CV_8UC3);
      EXPECT_EQ(image.cols, 64);

      // Persons 0 and 7 have equally large boxes, so the first wins; person_id 7 selects the
      // other one.
      const std::vector<Eigen::Vector3d> detections =
          sequence.ReadLandmarkDetections(c, frame, landmarks);
      ASSERT_EQ(detections.size(), 3u);
      EXPECT_EQ(detections[0], TestPerson(c, frame, 0).keypoints[1]);
      EXPECT_EQ(detections[1], Eigen::Vector3d::Zero());  // no OpenPose index
      EXPECT_EQ(detections[2], TestPerson(c, frame, 0).keypoints[14]);
      const std::vector<Eigen::Vector3d> other =
          sequence.ReadLandmarkDetections(c, frame, landmarks, 7);
      EXPECT_EQ(other[0], TestPerson(c + 50, frame, 7).keypoints[1]);
      // Nobody with that id: no detection rather than somebody else.
      for (const Eigen::Vector3d& d : sequence.ReadLandmarkDetections(c, frame, landmarks, 3))
        EXPECT_EQ(d, Eigen::Vector3d::Zero());
    }
  }

  ASSERT_TRUE(sequence.HasGroundTruth());
  const Motion motion = sequence.ReadGroundTruthMotion(3);
  EXPECT_EQ(motion.frame_ids, std::vector<int>({3, 4}));
  EXPECT_EQ(motion.frames[1], Eigen::VectorXd::Constant(3, -0.25));
  EXPECT_EQ(motion.fps, 25);
  const FramePoints points = sequence.ReadGroundTruthLandmarks();
  ASSERT_EQ(points.count(4), 1u);
  EXPECT_EQ(points.at(4)[0].second, Eigen::Vector3d(4, 5, 6.5));
  const DeformationSequence deformation = sequence.ReadGroundTruthDeformation(1);
  EXPECT_EQ(deformation.frames.at(3).translation, Eigen::Vector3d(1, 2, 3));
  const MeshSequence meshes = sequence.ReadGroundTruthMeshes(2);
  EXPECT_EQ(meshes.frames[0][1], Eigen::Vector3d(4, 5, 6));
}

TEST(SequenceTest, PathsAreRelativeInsideOneTreeAndAbsoluteAcrossTrees) {
  EXPECT_EQ(PathForSequence("/work/out/seq", "/work/shared/ddc/ddc.character"),
            "../../shared/ddc/ddc.character");
  EXPECT_EQ(PathForSequence("/work/out/seq", "/work/out/seq/char/c.character"), "char/c.character");
  EXPECT_EQ(PathForSequence("/work/out/seq", "/usr/share/assimp/models/X/BCN_Epileptic.X"),
            "/usr/share/assimp/models/X/BCN_Epileptic.X");
  EXPECT_EQ(PathForSequence("/work/seq", ""), "");
}

// A sequence copied elsewhere together with its character still opens (its paths are relative).
TEST(SequenceTest, MovedTreeKeepsItsCharacter) {
  const std::string root = testing::TempDir("sequence_moved");
  SequenceInfo info = TwoCameraInfo();
  info.character = root + "/tree/characters/person.character";
  info.graph = root + "/tree/characters/graph.json";
  CreateSequenceLayout(root + "/tree/seq", info, SmallRig());
  const SequenceInfo written = ReadSequenceInfo(sequence_layout::InfoPath(root + "/tree/seq"));
  EXPECT_EQ(written.character, "../characters/person.character");
  EXPECT_EQ(written.graph, "../characters/graph.json");
  fs::rename(root + "/tree", root + "/moved");
  const Sequence moved = Sequence::Open(root + "/moved/seq");
  EXPECT_EQ(fs::path(moved.CharacterPath()).lexically_normal(),
            fs::path(root + "/moved/characters/person.character"));
  EXPECT_EQ(fs::path(moved.GraphPath()).lexically_normal(),
            fs::path(root + "/moved/characters/graph.json"));
}

TEST(SequenceTest, CameraSubsetsKeepInfoOrder) {
  const std::string dir = testing::TempDir("sequence_subset");
  WriteTinySequence(dir);
  const Sequence one = Sequence::Open(dir, {"cam01"});
  ASSERT_EQ(one.NumCameras(), 1);
  EXPECT_EQ(one.rig().cameras[0].name, "cam01");
  EXPECT_EQ(one.MaskPath(0, 3), dir + "/masks/cam01/000003.png");
  EXPECT_EQ(cv::countNonZero(one.ReadMask(0, 3) != TestMask(1, 3, SmallRig().cameras[1])), 0);
  EXPECT_EQ(one.info().cameras.size(), 2u);  // info describes the whole sequence

  const Sequence both = Sequence::Open(dir, {"cam01", "cam00"});
  ASSERT_EQ(both.NumCameras(), 2);
  EXPECT_EQ(both.rig().cameras[0].name, "cam00");
  EXPECT_EQ(both.rig().cameras[1].name, "cam01");

  EXPECT_THAT(ErrorOf([&] {
                Sequence::Open(dir, {"cam00", "cam07"});
              }),
              HasSubstr(dir + "/sequence.json: no camera 'cam07' in the sequence; available: "
                              "cam00, cam01"));
  EXPECT_THAT(ErrorOf([&] { one.MaskPath(1, 3); }), HasSubstr("camera index 1 out of range"));
}

TEST(SequenceTest, MissingFilesAreNamed) {
  const std::string dir = testing::TempDir("sequence_missing");
  const SequenceInfo info = TwoCameraInfo();
  CreateSequenceLayout(dir, info, SmallRig());  // no ground truth, no per-frame files
  EXPECT_TRUE(fs::is_directory(dir + "/images/cam01"));
  EXPECT_TRUE(fs::is_directory(dir + "/masks/cam00"));
  EXPECT_TRUE(fs::is_directory(dir + "/keypoints/cam01"));
  const Sequence sequence = Sequence::Open(dir);
  EXPECT_FALSE(sequence.HasGroundTruth());
  const std::string mask = dir + "/masks/cam01/000004.png";
  EXPECT_THAT(ErrorOf([&] { sequence.ReadMask(1, 4); }),
              HasSubstr(mask + ": expected a mask image, file not found"));
  EXPECT_THAT(ErrorOf([&] { sequence.ReadImage(0, 3); }),
              HasSubstr(dir + "/images/cam00/000003.jpg: expected an image"));
  const std::string keypoints = dir + "/keypoints/cam00/000003_keypoints.json";
  EXPECT_THAT(ErrorOf([&] { sequence.ReadLandmarkDetections(0, 3, TestLandmarks()); }),
              HasSubstr(keypoints + ": expected an OpenPose keypoints file, file not found"));
  for (const Eigen::Vector3d& d :
       sequence.ReadLandmarkDetections(0, 3, TestLandmarks(), -1, MissingKeypoints::kNoDetection))
    EXPECT_EQ(d, Eigen::Vector3d::Zero());
  EXPECT_THAT(ErrorOf([&] { sequence.ReadGroundTruthMotion(); }),
              HasSubstr(dir + "/gt/motion.motion"));
  EXPECT_THAT(ErrorOf([&] { sequence.ReadGroundTruthLandmarks(); }),
              HasSubstr(dir + "/gt/landmarks3d.json"));

  // Unreadable and wrongly sized masks, a bad keypoints file.
  WriteText(mask, "not a png");
  EXPECT_THAT(ErrorOf([&] { sequence.ReadMask(1, 4); }),
              HasSubstr(mask + ": expected a mask image OpenCV can read"));
  ASSERT_TRUE(cv::imwrite(mask, cv::Mat(10, 10, CV_8U, cv::Scalar(255))));
  EXPECT_THAT(ErrorOf([&] { sequence.ReadMask(1, 4); }),
              HasSubstr(mask + ": expected a 64 x 48 mask (camera cam01), found 10 x 10"));
  // Images of another size than the camera's; a header claiming a huge image, which OpenCV
  // refuses with an exception that named no file.
  const std::string image = dir + "/images/cam00/000003.jpg";
  ASSERT_TRUE(cv::imwrite(image, cv::Mat(10, 12, CV_8UC3, cv::Scalar(0, 0, 255))));
  EXPECT_THAT(ErrorOf([&] { sequence.ReadImage(0, 3); }),
              HasSubstr(image + ": expected a 64 x 48 image (camera cam00), found 12 x 10"));
  WriteText(image, "P5\n100000 100000\n255\n");
  EXPECT_THAT(ErrorOf([&] { sequence.ReadImage(0, 3); }),
              HasSubstr(image + ": expected an image OpenCV can read, found an error: "));
  WriteText(mask, "P5\n100000 100000\n255\n");
  EXPECT_THAT(ErrorOf([&] { sequence.ReadMask(1, 4); }),
              HasSubstr(mask + ": expected a mask image OpenCV can read, found an error: "));
  WriteText(keypoints, "{\"people\": [{\"pose_keypoints_2d\": [1, 2]}]}");
  EXPECT_THAT(ErrorOf([&] { sequence.ReadLandmarkDetections(0, 3, TestLandmarks()); }),
              HasSubstr(keypoints));

  // Calibration missing, or lacking a listed camera.
  StudioRigOptions options;
  options.num_cameras = 1;
  WriteSkeletoolCalibration(dir + "/calibration.calibration", MakeStudioRig(options));
  EXPECT_THAT(ErrorOf([&] { Sequence::Open(dir); }),
              HasSubstr(dir + "/calibration.calibration: expected a camera 'cam01' (listed in "
                              "sequence.json); the calibration has: cam00"));
  EXPECT_NO_THROW(Sequence::Open(dir, {"cam00"}));
  fs::remove(dir + "/calibration.calibration");
  EXPECT_THAT(ErrorOf([&] { Sequence::Open(dir); }), HasSubstr(dir + "/calibration.calibration"));
  fs::remove(dir + "/sequence.json");
  EXPECT_THAT(ErrorOf([&] { Sequence::Open(dir); }),
              HasSubstr(dir + "/sequence.json: expected a sequence description"));
}

TEST(SequenceTest, BadSequenceJsonIsNamedOnOpen) {
  const std::string dir = testing::TempDir("sequence_bad_json");
  CreateSequenceLayout(dir, TwoCameraInfo(), SmallRig());
  std::string text = ReadFileToString(dir + "/sequence.json");
  WriteText(dir + "/sequence.json", std::string(text).replace(text.find("v1"), 2, "v9"));
  EXPECT_THAT(ErrorOf([&] { Sequence::Open(dir); }),
              HasSubstr(dir + "/sequence.json: expected \"format\": \"deepcap sequence v1\""));
  const size_t frames = text.find("\"frames\"");
  ASSERT_NE(frames, std::string::npos);
  WriteText(dir + "/sequence.json", text.substr(0, frames) + "\"frames\": [3, 4.5],\n" +
                                        text.substr(text.find('\n', text.find(']', frames)) + 1));
  EXPECT_THAT(ErrorOf([&] { Sequence::Open(dir); }),
              HasSubstr(dir + "/sequence.json: \"frames\"[1]: expected an integer, found 4.5"));
}

TEST(SequenceTest, LayoutRequiresTheInfoCamerasInTheRig) {
  const std::string dir = testing::TempDir("sequence_layout_bad");
  SequenceInfo info = TwoCameraInfo();
  info.cameras = {"cam01", "cam09"};
  EXPECT_THAT(ErrorOf([&] { CreateSequenceLayout(dir + "/seq", info, SmallRig()); }),
              HasSubstr(dir + "/seq/sequence.json: cannot write the sequence: camera 'cam09' is "
                              "not in the rig"));
  EXPECT_FALSE(fs::exists(dir + "/seq"));

  // The calibration holds the info's cameras in the info's order.
  info.cameras = {"cam01", "cam00"};
  info.landmarks = "/data/landmarks.json";
  CreateSequenceLayout(dir + "/seq", info, SmallRig());
  const Rig calibration = ReadSkeletoolCalibration(dir + "/seq/calibration.calibration");
  ASSERT_EQ(calibration.Size(), 2);
  EXPECT_EQ(calibration.cameras[0].name, "cam01");
  const Sequence sequence = Sequence::Open(dir + "/seq");
  EXPECT_EQ(sequence.rig().cameras[0].name, "cam01");
  EXPECT_EQ(sequence.LandmarksPath(), "/data/landmarks.json");  // absolute stays as is
}

}  // namespace
}  // namespace deepcap
