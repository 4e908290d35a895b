#include "io/json_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& contents) {
  try {
    ParseJson("f.json", contents);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

std::string Nested(int depth, const std::string& open = "[", const std::string& close = "]") {
  std::string text;
  for (int i = 0; i < depth; ++i) text += open;
  for (int i = 0; i < depth; ++i) text += close;
  return text;
}

// Issue 15: 100 000-deep arrays overflowed the stack in dump() (SIGSEGV) while readers built
// their messages; ParseJson now refuses deep nesting with the file and the line.
TEST(JsonUtil, RefusesNestingDeeperThanTheLimit) {
  EXPECT_NO_THROW(ParseJson("f.json", Nested(kMaxJsonDepth)));
  EXPECT_THAT(ErrorOf("{\"a\":\n" + Nested(kMaxJsonDepth) + "}"),
              HasSubstr("f.json:2: expected JSON nested at most 100 deep, found '[ at depth 101'"));
  EXPECT_THAT(ErrorOf("\n\n" + Nested(100000)),
              HasSubstr("f.json:3: expected JSON nested at most 100 deep"));
  EXPECT_THAT(ErrorOf(Nested(100000, "{\"k\":", "}")),
              HasSubstr("f.json:1: expected JSON nested at most 100 deep, found '{ at depth 101'"));
  // Brackets inside strings (escaped quotes included) are not nesting.
  EXPECT_NO_THROW(ParseJson(
      "f.json", "[\"" + std::string(1000, '[') + "\\\"" + std::string(1000, '{') + "\"]"));
}

// Issue 15: a number beyond the double range gave nlohmann's out_of_range message without the file.
TEST(JsonUtil, NumberOverflowNamesTheFileAndLine) {
  EXPECT_THAT(ErrorOf("{\"a\": 1,\n\"b\": [1,\n-1e309]}"),
              HasSubstr("f.json:3: expected valid JSON (number overflow parsing '-1e309')"));
  EXPECT_THAT(ErrorOf("[1,\n2,,]"),
              HasSubstr("f.json:2: expected valid JSON (parse error at line 2, column"));
}

TEST(JsonUtil, SyntaxErrorMessagesAreShortAndPrintable) {
  const std::string message = ErrorOf("[\"a\", \x01\xff" + std::string(100000, 'z') + "]");
  EXPECT_THAT(message, HasSubstr("f.json:1: expected valid JSON ("));
  EXPECT_LT(message.size(), 400u);
  for (char c : message) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << message;
}

TEST(JsonUtil, DescribeJsonIsBoundedAndPrintable) {
  EXPECT_EQ(DescribeJson(nlohmann::json(1.5)), "1.5");
  EXPECT_EQ(DescribeJson(nlohmann::json("mm")), "\"mm\"");
  EXPECT_EQ(DescribeJson(nlohmann::json::parse(R"({"a": [1, 2]})")), "{\"a\":[1,2]}");
  EXPECT_EQ(DescribeJson(nlohmann::json("\x01\xc3\xa9")), "\"\\u0001\\u00e9\"");
  const nlohmann::json big(std::vector<int>(1000000, 7));
  const std::string text = DescribeJson(big);
  EXPECT_EQ(text.substr(0, 8), "[7,7,7,7");
  EXPECT_LE(text.size(), 63u + 3u);
  EXPECT_EQ(text.substr(text.size() - 3), "...");
  // Deep values (built in code: the parser refuses them) print only their first levels.
  nlohmann::json deep = nlohmann::json::array();
  for (int i = 0; i < 50; ++i) deep = nlohmann::json::array({deep});
  EXPECT_EQ(DescribeJson(deep, 200), "[[[[[[[[[...]]]]]]]]]");
  EXPECT_LE(DescribeJson(nlohmann::json(std::string(100000, 'q'))).size(), 66u);
}

}  // namespace
}  // namespace deepcap
