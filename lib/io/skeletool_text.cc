#include "io/skeletool_text.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace deepcap {
namespace {

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

bool MatchesWords(const std::vector<std::string_view>& tokens,
                  const std::vector<std::string_view>& words) {
  if (tokens.size() < words.size()) return false;
  for (size_t i = 0; i < words.size(); ++i) {
    if (!EqualsIgnoringCase(tokens[i], words[i])) return false;
  }
  return true;
}

}  // namespace

void ExpectSkeletoolHeader(TextFile* file, std::string_view header) {
  std::vector<std::string_view> tokens;
  const std::string expected = "header '" + std::string(header) + "'";
  file->RequireTokens(&tokens, expected);
  std::vector<std::string_view> words;
  SplitTokens(header, &words);
  if (tokens.size() != words.size() || !MatchesWords(tokens, words)) {
    file->Fail(expected, JoinTokens(tokens));
  }
}

bool TokensStartWith(const std::vector<std::string_view>& tokens, std::string_view keyword) {
  std::vector<std::string_view> words;
  SplitTokens(keyword, &words);
  return MatchesWords(tokens, words);
}

int ParseSkeletoolCount(const TextFile& file, const std::vector<std::string_view>& tokens,
                        std::string_view keyword) {
  std::vector<std::string_view> words;
  SplitTokens(keyword, &words);
  const std::string expected = "'" + std::string(keyword) + " N'";
  if (tokens.size() != words.size() + 1 || !MatchesWords(tokens, words)) {
    file.Fail(expected, JoinTokens(tokens));
  }
  int count;
  if (!ParseInt(tokens.back(), &count) || count < 0) {
    file.Fail(expected + " with a count N >= 0", tokens.back());
  }
  return count;
}

int ParseFrameIndex(const TextFile& file, std::string_view token) {
  int index;
  if (ParseInt(token, &index)) return index;
  double value;
  if (ParseDouble(token, &value) && std::floor(value) == value &&
      std::abs(value) <= std::numeric_limits<int>::max()) {
    return static_cast<int>(value);
  }
  file.Fail("a frame index (an integer)", token);
}

std::string JoinTokens(const std::vector<std::string_view>& tokens, size_t first) {
  std::string joined;
  for (size_t i = first; i < tokens.size(); ++i) {
    if (i > first) joined += ' ';
    joined += tokens[i];
  }
  return joined;
}

void AppendDouble(std::string* out, double value) {
  // Shortest round-trip form (std::to_chars without a precision), so a write-read cycle is exact.
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

std::string FormatDouble(double value) {
  std::string text;
  AppendDouble(&text, value);
  return text;
}

void CheckWritableName(const std::string& path, const std::string& what, const std::string& name) {
  if (name.empty() || name.find_first_of(" \t\r\n") != std::string::npos) {
    throw Error(path + ": cannot write " + what + " '" + name +
                "': names must be non-empty and contain no whitespace");
  }
}

}  // namespace deepcap
