#include "core/error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace deepcap {
namespace {

using ::testing::HasSubstr;

// Issue 15: messages echoed raw binary bytes of the file and could be 800 KB long.
TEST(Error, FoundAndExpectedAreBoundedAndPrintable) {
  EXPECT_EQ(PrintableExcerpt("abc"), "abc");
  EXPECT_EQ(PrintableExcerpt(std::string("a\x00\x7f\xff\tb", 6)), "a\\x00\\x7F\\xFF\\x09b");
  EXPECT_EQ(PrintableExcerpt(std::string(100, 'x'), 10), std::string(10, 'x') + "...");
  EXPECT_EQ(PrintableExcerpt(std::string(10, 'x'), 10), std::string(10, 'x'));
  const std::string binary = "\x89PNG\r\n\x1a\n" + std::string(800000, '\x00');
  const std::string message = FormatFileError("f.skin", 3, "header 'X" + binary + "'", binary);
  EXPECT_THAT(message, HasSubstr("f.skin:3: expected header 'X\\x89PNG\\x0D\\x0A\\x1A\\x0A\\x00"));
  EXPECT_THAT(message, HasSubstr(", found '\\x89PNG\\x0D\\x0A\\x1A\\x0A\\x00\\x00"));
  EXPECT_LT(message.size(), 500u);
  for (char c : message) ASSERT_TRUE(c >= 0x20 && c < 0x7f) << message;
  EXPECT_EQ(FormatFileError("f", 0, "x"), "f: expected x");
}

}  // namespace
}  // namespace deepcap
