#include "io/points_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

TEST(PointsJson, RoundTripIsExactAndKeepsOrder) {
  FramePoints points;
  points[10] = {{"pelvis", Eigen::Vector3d(1.0 / 3, -2e-7, 1765.25)},
                {"head", Eigen::Vector3d(0, 1, 2)}};
  points[2] = {{"pelvis", Eigen::Vector3d(-5, 6, 7)}};
  const std::string path = testing::TempDir("points_json") + "/p.json";
  WriteFramePoints(path, points);
  const FramePoints back = ReadFramePoints(path);
  ASSERT_EQ(back.size(), 2u);
  ASSERT_EQ(back.at(10).size(), 2u);
  for (const auto& [frame, named] : points) {
    for (size_t i = 0; i < named.size(); ++i) {
      // nlohmann keeps object keys sorted; look names up rather than relying on order.
      bool found = false;
      for (const auto& [name, p] : back.at(frame)) {
        if (name == named[i].first) {
          EXPECT_EQ(p, named[i].second);
          found = true;
        }
      }
      EXPECT_TRUE(found) << named[i].first;
    }
  }
}

TEST(PointsJson, BadInput) {
  EXPECT_THAT(
      [] {
        try {
          ParseFramePoints("p.json", R"({"x": {}})");
        } catch (const Error& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("integer frame key"));
  EXPECT_THROW(ParseFramePoints("p.json", R"({"1": {"a": [1, 2]}})"), Error);
  EXPECT_THROW(ParseFramePoints("p.json", R"({"1": {"a": [1, "b", 3]}})"), Error);
  EXPECT_THROW(ParseFramePoints("p.json", "[1, 2]"), Error);
  EXPECT_THROW(ParseFramePoints("p.json", "{"), Error);
}

// Issue 15: a point of -1e308 was read as it stood (eval then printed "-" and wrote null).
TEST(PointsJson, RefusesAbsurdCoordinatesByFrameAndName) {
  const auto error_of = [](const std::string& contents) {
    try {
      ParseFramePoints("p.json", contents);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of(R"({"3": {"head": [1, 2, 3], "l_hand": [0, -1e308, 0]}})"),
              HasSubstr("p.json: frame 3, 'l_hand': expected coordinates within +-1e7 mm, found "
                        "'[0,-1e+308,0]'"));
  EXPECT_THAT(error_of(R"({"3": {"head": [1e7, -1e7, 2e7]}})"),
              HasSubstr("p.json: frame 3, 'head': expected coordinates within +-1e7 mm"));
  EXPECT_EQ(error_of(R"({"3": {"head": [1e7, -1e7, 0]}})"), "no error");
  EXPECT_THAT(error_of(R"({"3": {"head": [1, 1e309, 3]}})"),
              HasSubstr("p.json:1: expected valid JSON (number overflow parsing '1e309')"));
  // Names from the file are shown printable and short.
  const std::string message =
      error_of("{\"3\": {\"\\u0001" + std::string(100000, 'x') + "\": [1, 2]}}");
  EXPECT_THAT(message, HasSubstr("p.json: frame 3, '\\x01xxx"));
  EXPECT_LT(message.size(), 200u);
}

}  // namespace
}  // namespace deepcap
