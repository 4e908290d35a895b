#include "io/openpose.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "core/error.h"
#include "core/text_file.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

PersonKeypoints RandomPerson(int id, std::mt19937* rng) {
  std::uniform_real_distribution<double> pixel(0, 1920), confidence(0, 1);
  PersonKeypoints person;
  person.person_id = id;
  for (int k = 0; k < kBody25Count; ++k)
    person.keypoints.emplace_back(pixel(*rng), pixel(*rng), confidence(*rng));
  person.keypoints[3] = Eigen::Vector3d::Zero();  // undetected
  return person;
}

std::string Flat(int count, const std::string& value = "1.5") {
  std::string s = "[";
  for (int i = 0; i < count; ++i) s += (i ? "," : "") + value;
  return s + "]";
}

std::string ErrorOf(const std::string& contents) {
  try {
    ParseOpenPoseJson("frame_000.json", contents);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(OpenPoseTest, RoundTripIsExact) {
  std::mt19937 rng(7);
  const std::vector<PersonKeypoints> people = {RandomPerson(-1, &rng), RandomPerson(3, &rng)};
  const std::string path = testing::TempDir("openpose_rt") + "/frame_keypoints.json";
  WriteOpenPoseJson(path, people);
  const std::vector<PersonKeypoints> read = ReadOpenPoseJson(path);
  ASSERT_EQ(read.size(), people.size());
  for (size_t i = 0; i < people.size(); ++i) {
    EXPECT_EQ(read[i].person_id, people[i].person_id);
    ASSERT_EQ(read[i].keypoints.size(), 25u);
    for (int k = 0; k < kBody25Count; ++k) EXPECT_EQ(read[i].keypoints[k], people[i].keypoints[k]);
  }
  const std::string text = ReadFileToString(path);
  EXPECT_THAT(text, HasSubstr("\"version\":1.3"));
  EXPECT_THAT(text, HasSubstr("\"person_id\":[3]"));
}

TEST(OpenPoseTest, RoundTripLeavesOnlyTheOutput) {
  std::mt19937 rng(8);
  const std::string dir = testing::TempDir("openpose_files");
  WriteOpenPoseJson(dir + "/a.json", {RandomPerson(0, &rng)});
  WriteOpenPoseJson(dir + "/empty.json", {});
  EXPECT_TRUE(ReadOpenPoseJson(dir + "/empty.json").empty());
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 2);
}

TEST(OpenPoseTest, ParsesOpenPoseOutput) {
  const std::string json = R"({"version":1.3,"people":[{"person_id":[-1],"pose_keypoints_2d":)" +
                           Flat(75) +
                           R"(,"face_keypoints_2d":[]},{"person_id":4,"pose_keypoints_2d":)" +
                           Flat(75, "0") + R"(},{"pose_keypoints_2d":)" + Flat(75, "2") + "}]}";
  const std::vector<PersonKeypoints> people = ParseOpenPoseJson("x.json", json);
  ASSERT_EQ(people.size(), 3u);
  EXPECT_EQ(people[0].person_id, -1);
  EXPECT_EQ(people[1].person_id, 4);
  EXPECT_EQ(people[2].person_id, -1);
  EXPECT_EQ(people[0].keypoints[24], Eigen::Vector3d(1.5, 1.5, 1.5));
  EXPECT_EQ(people[1].keypoints[0], Eigen::Vector3d::Zero());
}

TEST(OpenPoseTest, SelectsPersonByIdAndByBox) {
  std::vector<PersonKeypoints> people(3);
  for (int i = 0; i < 3; ++i) {
    people[i].person_id = 10 + i;
    people[i].keypoints.assign(kBody25Count, Eigen::Vector3d::Zero());
  }
  // Person 0: a 100 x 100 box; person 1: 200 x 300; person 2: a huge box but only from
  // zero-confidence keypoints, plus a single confident one.
  people[0].keypoints[0] = {0, 0, 0.9};
  people[0].keypoints[1] = {100, 100, 0.9};
  people[1].keypoints[0] = {500, 500, 0.5};
  people[1].keypoints[4] = {700, 800, 0.2};
  people[2].keypoints[0] = {0, 0, 0};
  people[2].keypoints[1] = {1900, 1000, 0};
  people[2].keypoints[2] = {50, 50, 0.7};
  EXPECT_EQ(SelectPerson(people), 1);
  EXPECT_EQ(SelectPerson(people, 12), 2);
  EXPECT_EQ(SelectPerson(people, 10), 0);
  EXPECT_EQ(SelectPerson(people, 99), -1);  // no fallback for an explicit id
  people[1].keypoints[4][2] = 0;            // now person 1 has a single point: area 0
  EXPECT_EQ(SelectPerson(people), 0);
  EXPECT_EQ(SelectPerson({}), -1);
  std::vector<PersonKeypoints> nobody(1);
  nobody[0].keypoints.assign(kBody25Count, Eigen::Vector3d::Zero());
  EXPECT_EQ(SelectPerson(nobody), -1);
}

// Issue 15: a 100 000-deep array overflowed the stack (SIGSEGV) in nlohmann's dump() while the
// "found" text was built; a number beyond the double range and long values gave messages without
// the file or of hundreds of KB.
TEST(OpenPoseTest, DeepOverflowingAndLongValuesGiveShortErrorsNamingTheFile) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  for (const std::string& json :
       {R"({"people":[{"pose_keypoints_2d":)" + deep + "}]}", R"({"people":[)" + deep + "]}",
        R"({"people":[{"person_id":)" + deep + R"(,"pose_keypoints_2d":)" + Flat(75) + "}]}"}) {
    const std::string message = ErrorOf(json);
    EXPECT_THAT(message, HasSubstr("frame_000.json:1: expected JSON nested at most 100 deep"));
    EXPECT_LT(message.size(), 200u);
  }
  EXPECT_THAT(ErrorOf(R"({"people":[{"pose_keypoints_2d":)" + Flat(75, "1e309") + "}]}"),
              HasSubstr("frame_000.json:1: expected valid JSON (number overflow parsing '1e309')"));
  std::string many = "[" + std::string(800000, ' ') + "\"x\"";
  for (int i = 0; i < 1000; ++i) many += ",\"\\u0007" + std::string(100, 'y') + "\"";
  const std::string first74 = Flat(74).substr(0, Flat(74).size() - 1);  // without its ']'
  const std::string message =
      ErrorOf(R"({"people":[{"pose_keypoints_2d":)" + first74 + "," + many + "]]}]}");
  EXPECT_THAT(message, HasSubstr("frame_000.json: expected people[0].pose_keypoints_2d[74] as a "
                                 "number, found '[\"x\",\"\\u0007yyy"));
  EXPECT_LT(message.size(), 200u);
}

// Issue 15: a keypoint of -1e308 was read as it stood (garbage detections, an infinite box in
// SelectPerson). Degenerate detector output reads as no detection (see openpose.h).
TEST(OpenPoseTest, DegenerateKeypointsReadAsMissingDetections) {
  std::string flat = "[-1e308,5,0.9, 1e8,5,0.9, 5,-2e7,0.8, 10,20,-0.5, 30,40,0.7";
  for (int k = 5; k < kBody25Count; ++k) flat += ",1,2,0.5";
  flat += "]";
  const std::vector<PersonKeypoints> people =
      ParseOpenPoseJson("x.json", R"({"people":[{"pose_keypoints_2d":)" + flat + "}]}");
  ASSERT_EQ(people.size(), 1u);
  const std::vector<Eigen::Vector3d>& k = people[0].keypoints;
  EXPECT_EQ(k[0], Eigen::Vector3d::Zero());  // |x| > 1e7 px
  EXPECT_EQ(k[1], Eigen::Vector3d::Zero());
  EXPECT_EQ(k[2], Eigen::Vector3d::Zero());
  EXPECT_EQ(k[3], Eigen::Vector3d(10, 20, 0));  // a negative confidence is 0
  EXPECT_EQ(k[4], Eigen::Vector3d(30, 40, 0.7));
  EXPECT_EQ(k[5], Eigen::Vector3d(1, 2, 0.5));
  EXPECT_EQ(people[0].degenerate, (std::vector<int>{0, 1, 2, 3}));
  // Within the bound, keypoints are kept as detected.
  const std::vector<PersonKeypoints> edge =
      ParseOpenPoseJson("x.json", R"({"people":[{"pose_keypoints_2d":)" + Flat(75, "-1e7") + "}]}");
  EXPECT_EQ(edge[0].keypoints[0], Eigen::Vector3d(-1e7, -1e7, 0));
}

// Issue 15: NaN and infinities as writers spell them (Python's NaN/Infinity, printf's nan/inf,
// JavaScript's null) made the whole file invalid JSON, so mvbl stopped at the frame; a +inf
// confidence passed through as a weight of infinity. They read as missing detections, listed.
TEST(OpenPoseTest, NonFiniteValuesReadAsMissingDetections) {
  std::string flat = "[NaN,5,0.9, 5,Infinity,0.9, 5,6,-Infinity, 7,8,nan, 1,2,-nan, 3,4,inf";
  flat += ", -inf,1,0.5, 9,9,null, 2,3,-nan(ind), 10,20,0.7";
  for (int k = 10; k < kBody25Count; ++k) flat += ",1,2,0.5";
  flat += "]";
  // Words inside strings are names, not numbers: they stay.
  const std::vector<PersonKeypoints> people = ParseOpenPoseJson(
      "x.json", R"({"version":"NaN inf","people":[{"pose_keypoints_2d":)" + flat + "}]}");
  ASSERT_EQ(people.size(), 1u);
  const std::vector<Eigen::Vector3d>& k = people[0].keypoints;
  for (int i : {0, 1, 6})
    EXPECT_EQ(k[i], Eigen::Vector3d::Zero()) << i;  // a non-finite coordinate: no detection
  EXPECT_EQ(k[2], Eigen::Vector3d(5, 6, 0));        // a non-finite confidence: 0
  EXPECT_EQ(k[3], Eigen::Vector3d(7, 8, 0));
  EXPECT_EQ(k[5], Eigen::Vector3d(3, 4, 0));
  EXPECT_EQ(k[9], Eigen::Vector3d(10, 20, 0.7));
  EXPECT_EQ(people[0].degenerate, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  for (const Eigen::Vector3d& keypoint : k) EXPECT_TRUE(keypoint.allFinite());
  // A word that is no number is still invalid JSON, and a string still no number.
  EXPECT_THAT(ErrorOf(R"({"people":[{"pose_keypoints_2d":)" + Flat(75, "nope") + "}]}"),
              HasSubstr("frame_000.json:1: expected valid JSON"));
  EXPECT_THAT(ErrorOf(R"({"people":[{"pose_keypoints_2d":)" + Flat(75, "\"NaN\"") + "}]}"),
              HasSubstr("expected people[0].pose_keypoints_2d[0] as a number, found '\"NaN\"'"));
}

TEST(OpenPoseTest, BadInputs) {
  EXPECT_THAT(ErrorOf(R"({"people":[{"pose_keypoints_2d":)" + Flat(74) + "}]}"),
              HasSubstr("frame_000.json: expected people[0].pose_keypoints_2d with 75 numbers, "
                        "found '74 values'"));
  EXPECT_THAT(ErrorOf(R"({"people":[{"pose_keypoints_2d":)" + Flat(75) +
                      R"(},{"pose_keypoints_2d":[1,"a")" + Flat(73).replace(0, 1, ",") + "}]}"),
              HasSubstr("frame_000.json: expected people[1].pose_keypoints_2d[1] as a number, "
                        "found '\"a\"'"));
  EXPECT_THAT(ErrorOf(R"({"people":[{"person_id":"x","pose_keypoints_2d":)" + Flat(75) + "}]}"),
              HasSubstr("frame_000.json: expected people[0].person_id as an integer"));
  EXPECT_THAT(ErrorOf(R"({"people":[{"face_keypoints_2d":[]}]})"),
              HasSubstr("frame_000.json: expected people[0].pose_keypoints_2d"));
  EXPECT_THAT(ErrorOf(R"({"version":1.3})"),
              HasSubstr("frame_000.json: expected an object with a \"people\" array"));
  // Invalid JSON: the file and the line of nlohmann's position.
  EXPECT_THAT(ErrorOf("{\"version\":1.3,\n\"people\":[\n{\"pose_keypoints_2d\":[1,2,}]}"),
              HasSubstr("frame_000.json:3: expected valid JSON"));
  EXPECT_THAT(ErrorOf(""), HasSubstr("frame_000.json:1: expected valid JSON"));
  try {
    ReadOpenPoseJson("/nonexistent/k.json");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/k.json"));
  }
  // A person without 25 keypoints is refused before anything is written.
  const std::string path = testing::TempDir("openpose_bad") + "/out.json";
  std::vector<PersonKeypoints> bad(1);
  bad[0].keypoints.resize(3);
  try {
    WriteOpenPoseJson(path, bad);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": cannot write people[0]: expected 25 keypoints"));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace deepcap
