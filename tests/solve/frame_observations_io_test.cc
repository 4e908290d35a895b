#include "solve/frame_observations_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "io/openpose.h"
#include "model/studio_rig.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

// Two cameras of 64 x 48 pixels, frames 3 and 4, with masks and detections written per test.
struct TinySequence {
  std::string dir;
  SequenceInfo info;
  Rig rig;
};

TinySequence MakeTinySequence(const std::string& name) {
  TinySequence s;
  s.dir = testing::TempDir(name);
  s.info.character = "person.character";
  s.info.frames = {3, 4};
  s.info.cameras = {"cam00", "cam01"};
  StudioRigOptions options;
  options.num_cameras = 2;
  options.width = 64;
  options.height = 48;
  s.rig = MakeStudioRig(options);
  CreateSequenceLayout(s.dir, s.info, s.rig);
  return s;
}

// A rectangle whose corner depends on camera and frame, so mix-ups show.
cv::Mat TestMask(int camera, int frame) {
  cv::Mat mask(48, 64, CV_8U, cv::Scalar(0));
  mask(cv::Rect(5 + camera, 3 + frame, 20, 30)).setTo(255);
  return mask;
}

// Keypoint k at (10 k + camera, 100 + frame + k), confidence 0.9.
PersonKeypoints TestPerson(int camera, int frame) {
  PersonKeypoints person;
  for (int k = 0; k < kBody25Count; ++k)
    person.keypoints.emplace_back(10.0 * k + camera, 100.0 + frame + k, 0.9);
  return person;
}

LandmarkSet TestLandmarks() {
  LandmarkSet set;
  for (const auto& [name, index] : {std::pair<const char*, int>{"neck", 1}, {"head_top", -1}}) {
    Landmark landmark;
    landmark.name = name;
    landmark.joint = 0;
    landmark.openpose_index = index;
    set.landmarks.push_back(landmark);
  }
  return set;
}

void WriteFrame(const TinySequence& s, int camera, int frame, bool mask, bool keypoints) {
  const std::string& name = s.info.cameras[camera];
  if (mask)
    ASSERT_TRUE(
        cv::imwrite(sequence_layout::MaskPath(s.dir, name, frame), TestMask(camera, frame)));
  if (keypoints)
    WriteOpenPoseJson(sequence_layout::KeypointsPath(s.dir, name, frame),
                      {TestPerson(camera, frame)});
}

TEST(ReadFrameObservations, ReadsEveryCameraOfAFrame) {
  const TinySequence s = MakeTinySequence("observations_normal");
  for (int c = 0; c < 2; ++c) WriteFrame(s, c, 4, true, true);
  const Sequence sequence = Sequence::Open(s.dir);
  ObservationRequest request;
  request.silhouettes = request.contours = true;
  std::vector<cv::Mat> masks;
  const FrameObservations o = ReadFrameObservations(sequence, 4, TestLandmarks(), request, &masks);
  ASSERT_EQ(o.keypoints.size(), 2u);
  ASSERT_EQ(o.distance_fields.size(), 2u);
  ASSERT_EQ(o.contours.size(), 2u);
  ASSERT_EQ(masks.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    ASSERT_EQ(o.keypoints[c].size(), 2u);
    EXPECT_EQ(o.keypoints[c][0], TestPerson(c, 4).keypoints[1]);
    EXPECT_EQ(o.keypoints[c][1], Eigen::Vector3d::Zero());  // no OpenPose keypoint
    EXPECT_EQ(cv::countNonZero(masks[c] != TestMask(c, 4)), 0);
    EXPECT_EQ(o.distance_fields[c].width(), 64);
    EXPECT_FALSE(o.contours[c].empty());
  }
  // Keypoints only: the masks are not even read.
  const FrameObservations plain = ReadFrameObservations(sequence, 4, TestLandmarks());
  EXPECT_EQ(plain.keypoints, o.keypoints);
  EXPECT_TRUE(plain.distance_fields.empty());
  EXPECT_TRUE(plain.contours.empty());
}

TEST(ReadFrameObservations, AMissingKeypointFileOrPersonIsAFrameWithoutDetections) {
  const TinySequence s = MakeTinySequence("observations_no_keypoints");
  WriteFrame(s, 0, 3, true, false);  // no OpenPose file
  WriteFrame(s, 1, 3, true, false);
  WriteOpenPoseJson(sequence_layout::KeypointsPath(s.dir, "cam01", 3), {});  // nobody detected
  const Sequence sequence = Sequence::Open(s.dir);
  ObservationRequest request;
  request.silhouettes = true;
  const FrameObservations o = ReadFrameObservations(sequence, 3, TestLandmarks(), request);
  ASSERT_EQ(o.keypoints.size(), 2u);
  for (const std::vector<Eigen::Vector3d>& camera : o.keypoints) {
    ASSERT_EQ(camera.size(), 2u);
    for (const Eigen::Vector3d& d : camera) EXPECT_EQ(d, Eigen::Vector3d::Zero());
  }
  EXPECT_EQ(o.distance_fields.size(), 2u);
}

// Issue 15: degenerate frames are read, not refused, and the observations say what was wrong:
// an empty mask (the person left camera 0's view) and a full one give that camera no silhouette
// (an empty distance field, which the silhouette term skips, instead of the constant w + h at
// every boundary vertex) and no contour; NaN, infinite and negative values in the OpenPose file
// read as missing detections, named by camera and landmark.
TEST(ReadFrameObservations, DegenerateMasksAndKeypointsAreNamedInTheWarnings) {
  const TinySequence s = MakeTinySequence("observations_degenerate");
  ASSERT_TRUE(cv::imwrite(sequence_layout::MaskPath(s.dir, "cam00", 3),
                          cv::Mat(48, 64, CV_8U, cv::Scalar(0))));
  ASSERT_TRUE(cv::imwrite(sequence_layout::MaskPath(s.dir, "cam01", 3),
                          cv::Mat(48, 64, CV_8U, cv::Scalar(255))));
  WriteFrame(s, 0, 3, false, true);
  std::string flat = "[";
  for (int k = 0; k < kBody25Count; ++k)
    flat += std::string(k ? "," : "") + (k == 1 ? "NaN,Infinity,-0.5" : "1,2,0.9");
  std::ofstream(sequence_layout::KeypointsPath(s.dir, "cam01", 3))
      << R"({"version":1.3,"people":[{"pose_keypoints_2d":)" << flat << "]}]}";
  const Sequence sequence = Sequence::Open(s.dir);
  ObservationRequest request;
  request.silhouettes = request.contours = true;
  std::vector<cv::Mat> masks;
  const FrameObservations o = ReadFrameObservations(sequence, 3, TestLandmarks(), request, &masks);
  EXPECT_EQ(o.warnings,
            (std::vector<std::string>{"empty_mask:cam00", "invalid_keypoint:cam01/landmark 0",
                                      "full_mask:cam01"}));
  ASSERT_EQ(o.distance_fields.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(o.distance_fields[c].width(), 0) << c;  // no silhouette in this camera
    EXPECT_TRUE(o.contours[c].empty()) << c;
    EXPECT_EQ(masks[c].cols, 64) << c;  // the masks themselves are as read
  }
  EXPECT_EQ(o.keypoints[0][0], TestPerson(0, 3).keypoints[1]);
  EXPECT_EQ(o.keypoints[1][0], Eigen::Vector3d::Zero());
  // A frame without anything degenerate has no warnings.
  WriteFrame(s, 0, 4, true, true);
  WriteFrame(s, 1, 4, true, true);
  EXPECT_TRUE(ReadFrameObservations(sequence, 4, TestLandmarks(), request).warnings.empty());
}

TEST(ReadFrameObservations, AMissingMaskIsAnErrorNamingTheFile) {
  const TinySequence s = MakeTinySequence("observations_no_mask");
  WriteFrame(s, 0, 3, true, true);
  WriteFrame(s, 1, 3, false, true);
  const Sequence sequence = Sequence::Open(s.dir);
  ObservationRequest request;
  request.silhouettes = true;
  const std::string mask = s.dir + "/masks/cam01/000003.png";
  try {
    ReadFrameObservations(sequence, 3, TestLandmarks(), request);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(mask + ": expected a mask image, file not found"));
  }
  std::vector<cv::Mat> masks;
  EXPECT_THROW(ReadFrameObservations(sequence, 3, TestLandmarks(), {}, &masks), Error);
  // Without silhouettes nor masks, the mask is not needed.
  EXPECT_EQ(ReadFrameObservations(sequence, 3, TestLandmarks()).keypoints.size(), 2u);
}

}  // namespace
}  // namespace deepcap
