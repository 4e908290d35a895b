#include "io/landmarks_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

Skeleton SmallSkeleton() {
  Skeleton s;
  Joint a;
  a.name = "hip";
  Joint b;
  b.name = "knee";
  b.parent = 0;
  b.offset = Eigen::Vector3d(0, -400, 0);
  s.joints = {a, b};
  Marker m;
  m.name = "kneecap";
  m.joint = 1;
  m.offset = Eigen::Vector3d(0, 0, 50);
  s.markers = {m};
  s.Finalize();
  return s;
}

TEST(LandmarksIo, RoundTrip) {
  const Skeleton s = SmallSkeleton();
  LandmarkSet set;
  Landmark hip;
  hip.name = "r_hip";
  hip.joint = 0;
  hip.offset = Eigen::Vector3d(0.125, -3, 7);
  hip.openpose_index = 9;
  hip.in_eval14 = true;
  Landmark knee;
  knee.name = "r_knee";
  knee.marker = 0;
  knee.joint = 1;
  set.landmarks = {hip, knee};
  const std::string path = testing::TempDir("landmarks_io") + "/l.json";
  WriteLandmarks(path, set, s);
  const LandmarkSet back = ReadLandmarks(path, s);
  ASSERT_EQ(back.Size(), 2);
  EXPECT_EQ(back.landmarks[0].name, "r_hip");
  EXPECT_EQ(back.landmarks[0].offset, hip.offset);
  EXPECT_EQ(back.landmarks[0].openpose_index, 9);
  EXPECT_TRUE(back.landmarks[0].in_eval14);
  EXPECT_EQ(back.landmarks[1].marker, 0);
  EXPECT_EQ(back.landmarks[1].joint, 1);
  EXPECT_EQ(back.landmarks[1].openpose_index, -1);
  EXPECT_FALSE(back.landmarks[1].in_eval14);
}

TEST(LandmarksIo, BadInputNamesTheProblem) {
  const Skeleton s = SmallSkeleton();
  auto error_of = [&](const std::string& text) {
    try {
      ParseLandmarks("l.json", text, s);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of(R"({"landmarks": [{"name": "x", "joint": "elbow"}]})"),
              HasSubstr("unknown joint 'elbow'"));
  EXPECT_THAT(error_of(R"({"landmarks": [{"name": "x", "marker": "nose"}]})"),
              HasSubstr("unknown marker 'nose'"));
  EXPECT_THAT(error_of(R"({"landmarks": [{"name": "x", "joint": "hip", "offset": [1, 2]}]})"),
              HasSubstr("\"offset\": [x, y, z]"));
  EXPECT_THAT(error_of(R"({"landmarks": [{"name": "x", "joint": "hip", "openpose": 30}]})"),
              HasSubstr("out of [0, 24]"));
  EXPECT_THAT(
      error_of(R"({"landmarks": [{"name": "x", "joint": "hip"}, {"name": "x", "joint": "hip"}]})"),
      HasSubstr("duplicate"));
  EXPECT_THAT(error_of("{\"landmarks\": [\n{\"name\": }]}"), HasSubstr("l.json:2"));
  EXPECT_THAT(error_of(R"({"points": []})"), HasSubstr("\"landmarks\" array"));
  // Issue 15: a value of the wrong type gave nlohmann's message alone, without the file.
  EXPECT_THAT(error_of(R"({"landmarks": [{"name": "x", "marker": 3}]})"),
              HasSubstr("l.json: expected JSON of the documented types (type must be string, but "
                        "is number)"));
}

}  // namespace
}  // namespace deepcap

namespace deepcap {
namespace {

TEST(LandmarksIo, RestPositionBecomesAJointLocalOffset) {
  Skeleton s = SmallSkeleton();
  s.joints[0].type = JointType::kRevolute;
  s.joints[0].axis = Eigen::Vector3d::UnitZ();
  s.dofs = {Dof{"hip_z", false, 0, 0, {{0, 1.0}}}};
  s.Finalize();
  const Eigen::VectorXd rest = Eigen::VectorXd::Constant(1, M_PI / 2);
  const LandmarkSet set = ParseLandmarks(
      "l.json", R"({"landmarks": [{"name": "a", "joint": "knee", "rest_position": [410, 0, 5]}]})",
      s, &rest);
  // knee at rest: the hip turned 90 deg about z moves its -400 y offset to +400 x.
  EXPECT_LT((set.landmarks[0].offset - Eigen::Vector3d(0, -10, 5)).norm(), 1e-9);
  EXPECT_THROW(
      ParseLandmarks(
          "l.json",
          R"({"landmarks": [{"name": "a", "joint": "knee", "rest_position": [1, 2, 3]}]})", s),
      Error);
}

}  // namespace
}  // namespace deepcap
