#include "core/text_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

TEST(TextFile, CrlfAndLfGiveTheSameLines) {
  TextFile lf("a.txt", "one two\n\n three\t4\n");
  TextFile crlf("b.txt", "one two\r\n\r\n three\t4\r\n");
  std::vector<std::string_view> a, b;
  while (lf.NextTokens(&a)) {
    ASSERT_TRUE(crlf.NextTokens(&b));
    EXPECT_EQ(a, b);
    EXPECT_EQ(lf.line_number(), crlf.line_number());
  }
  EXPECT_FALSE(crlf.NextTokens(&b));
  EXPECT_EQ(lf.line_number(), 3);
}

TEST(TextFile, ErrorsNameFileLineAndExpectation) {
  TextFile file("data.motion", "header\n1 2 x\n");
  std::vector<std::string_view> tokens;
  file.NextTokens(&tokens);
  file.NextTokens(&tokens);
  try {
    file.ParseDouble(tokens[2], "dof value");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("data.motion:2"));
    EXPECT_THAT(e.what(), HasSubstr("expected dof value"));
    EXPECT_THAT(e.what(), HasSubstr("'x'"));
  }
  EXPECT_THROW(file.RequireTokens(&tokens, "more"), Error);
}

TEST(TextFile, NumberParsing) {
  double d;
  int i;
  EXPECT_TRUE(ParseDouble("-1.5e-3", &d));
  EXPECT_DOUBLE_EQ(d, -1.5e-3);
  EXPECT_TRUE(ParseDouble("+2", &d));
  EXPECT_FALSE(ParseDouble("1.0x", &d));
  EXPECT_FALSE(ParseDouble("", &d));
  EXPECT_TRUE(ParseInt("42", &i));
  EXPECT_FALSE(ParseInt("4.2", &i));
  // Issue 15: from_chars reads "nan" and "inf"; no format here holds them.
  for (const char* bad : {"nan", "-nan", "NaN", "inf", "-inf", "+infinity", "1e309", "-1e400"})
    EXPECT_FALSE(ParseDouble(bad, &d)) << bad;
  EXPECT_TRUE(ParseDouble("-1e308", &d));
  TextFile file("m.motion", "0 nan 1e309 +\n");
  std::vector<std::string_view> tokens;
  file.NextTokens(&tokens);
  try {
    file.ParseDouble(tokens[1], "value");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "m.motion:1: expected value (a finite number), found 'nan'");
  }
  try {
    file.ParseDouble(tokens[2], "value");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "m.motion:1: expected value (a finite number), found '1e309'");
  }
  try {
    file.ParseDouble(tokens[3], "value");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "m.motion:1: expected value (a number), found '+'");
  }
}

TEST(AtomicFile, WritesAndLeavesNothingOnFailure) {
  const auto dir = std::filesystem::temp_directory_path() / "deepcap_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  WriteStringAtomically(path, "hello");
  EXPECT_EQ(ReadFileToString(path), "hello");
  EXPECT_THROW(WriteFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "partial";
                                     throw Error("boom");
                                   }),
               Error);
  EXPECT_EQ(ReadFileToString(path), "hello");  // the old file survives
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    files += entry.is_regular_file();
  EXPECT_EQ(files, 1);  // no temporary left behind
  EXPECT_THROW(ReadFileToString((dir / "missing.txt").string()), Error);
}

}  // namespace
}  // namespace deepcap
