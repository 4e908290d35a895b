#include "io/deformation_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

TEST(DeformationIo, RoundTripIsExact) {
  DeformationSequence s;
  s.num_nodes = 4;
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  for (int f : {0, 7, 12}) {
    NodeDeformation d;
    d.euler = Eigen::VectorXd::NullaryExpr(12, [&] { return n(rng); });
    d.translation = Eigen::VectorXd::NullaryExpr(12, [&] { return 100 * n(rng); });
    s.frames[f] = d;
  }
  const std::string path = testing::TempDir("deformation_io") + "/d.json";
  WriteDeformation(path, s);
  const DeformationSequence back = ReadDeformation(path, 4);
  ASSERT_EQ(back.frames.size(), 3u);
  for (const auto& [f, d] : s.frames) {
    EXPECT_EQ(back.frames.at(f).euler, d.euler);
    EXPECT_EQ(back.frames.at(f).translation, d.translation);
  }
}

TEST(DeformationIo, MissingArraysAreZeroAndBadInputIsNamed) {
  const DeformationSequence s = ParseDeformation(
      "d.json",
      R"({"format": "deepcap deformation v1", "nodes": 1, "frames": {"3": {"T": [1, 2, 3]}}})");
  EXPECT_EQ(s.frames.at(3).euler, Eigen::VectorXd::Zero(3));
  EXPECT_EQ(s.frames.at(3).translation, Eigen::Vector3d(1, 2, 3));
  auto error_of = [](const std::string& text, int nodes = -1) {
    try {
      ParseDeformation("d.json", text, nodes);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of(R"({"format": "other", "nodes": 1, "frames": {}})"),
              HasSubstr("\"format\""));
  EXPECT_THAT(
      error_of(R"({"format": "deepcap deformation v1", "nodes": 1, "frames": {"0": {"A": [1]}}})"),
      HasSubstr("frame 0: expected \"A\" with 3 numbers, found 1"));
  EXPECT_THAT(error_of(R"({"format": "deepcap deformation v1", "nodes": 2, "frames": {}})", 3),
              HasSubstr("expected 3 nodes"));
  EXPECT_THAT(error_of(R"({"format": "deepcap deformation v1", "nodes": 1, "frames": {"x": {}}})"),
              HasSubstr("integer frame key"));
  EXPECT_THAT(
      error_of(
          R"({"format": "deepcap deformation v1", "nodes": 1, "frames": {"0": {"T": [1, "a", 3]}}})"),
      HasSubstr("expected a number"));
  // Issue 15: a value of the wrong type gave nlohmann's message alone, without the file.
  EXPECT_THAT(error_of(R"({"format": 7, "nodes": 1, "frames": {}})"),
              HasSubstr("d.json: expected JSON of the documented types (type must be string, but "
                        "is number)"));
}

}  // namespace
}  // namespace deepcap
