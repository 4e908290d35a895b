#include "io/skeletool_text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>

#include "core/error.h"

namespace deepcap {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& run) {
  try {
    run();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(SkeletoolText, FormatDoubleReadsBackExactly) {
  std::mt19937_64 random(7);
  std::uniform_int_distribution<uint64_t> bits;
  for (int i = 0; i < 10000; ++i) {
    const uint64_t b = bits(random);
    double value;
    std::memcpy(&value, &b, sizeof(value));
    if (!std::isfinite(value)) continue;
    double back;
    ASSERT_TRUE(ParseDouble(FormatDouble(value), &back)) << FormatDouble(value);
    ASSERT_EQ(std::memcmp(&value, &back, sizeof(value)), 0) << FormatDouble(value);
  }
  EXPECT_EQ(FormatDouble(0.1), "0.1");  // shortest form, not 0.10000000000000001
  EXPECT_EQ(FormatDouble(1000), "1000");
  EXPECT_EQ(FormatDouble(-2.5), "-2.5");
}

TEST(SkeletoolText, HeaderIgnoresCaseAndSpacing) {
  TextFile file("x.motion", "\n  skeletool   MOTION file v1.0  \r\n1 2\n");
  ExpectSkeletoolHeader(&file, "Skeletool Motion File V1.0");
  EXPECT_EQ(file.line_number(), 2);
  TextFile wrong("x.motion", "Skeletool Motion File\n");
  EXPECT_THAT(ErrorOf([&] { ExpectSkeletoolHeader(&wrong, "Skeletool Motion File V1.0"); }),
              AllOf(HasSubstr("x.motion:1:"), HasSubstr("'Skeletool Motion File V1.0'"),
                    HasSubstr("found 'Skeletool Motion File'")));
}

TEST(SkeletoolText, CountLines) {
  TextFile file("x.skeleton", "");
  EXPECT_EQ(ParseSkeletoolCount(file, {"scaling", "joints:", "3"}, "scaling joints:"), 3);
  EXPECT_THAT(ErrorOf([&] {
                ParseSkeletoolCount(file, {"joints:", "many"}, "joints:");
              }),
              AllOf(HasSubstr("x.skeleton"), HasSubstr("'joints: N'"), HasSubstr("'many'")));
  EXPECT_THAT(ErrorOf([&] {
                ParseSkeletoolCount(file, {"dofs:", "3"}, "joints:");
              }),
              HasSubstr("found 'dofs: 3'"));
  EXPECT_TRUE(TokensStartWith({"textureEntries:", "0"}, "textureEntries:"));
  EXPECT_FALSE(TokensStartWith({"texture"}, "textureEntries:"));
}

TEST(SkeletoolText, FrameIndices) {
  TextFile file("x.meshes", "");
  EXPECT_EQ(ParseFrameIndex(file, "42"), 42);
  EXPECT_EQ(ParseFrameIndex(file, "42.0"), 42);
  EXPECT_EQ(ParseFrameIndex(file, "-3"), -3);
  EXPECT_THROW(ParseFrameIndex(file, "4.5"), Error);
  EXPECT_THROW(ParseFrameIndex(file, "1e30"), Error);
}

}  // namespace
}  // namespace deepcap
