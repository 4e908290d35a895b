#include "core/text_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace deepcap {

std::string ReadFileToString(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void SplitTokens(std::string_view line, std::vector<std::string_view>* tokens) {
  tokens->clear();
  size_t i = 0;
  const size_t n = line.size();
  while (i < n) {
    while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    size_t j = i;
    while (j < n && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) tokens->push_back(line.substr(i, j - i));
    i = j;
  }
}

TextFile::TextFile(const std::string& path) : name_(path), contents_(ReadFileToString(path)) {}

TextFile::TextFile(std::string name, std::string contents)
    : name_(std::move(name)), contents_(std::move(contents)) {}

bool TextFile::NextLine(std::string_view* line) {
  if (pos_ >= contents_.size()) return false;
  size_t end = contents_.find('\n', pos_);
  if (end == std::string::npos) end = contents_.size();
  size_t stop = end;
  if (stop > pos_ && contents_[stop - 1] == '\r') --stop;
  *line = std::string_view(contents_).substr(pos_, stop - pos_);
  pos_ = end + 1;
  ++line_number_;
  return true;
}

bool TextFile::NextTokens(std::vector<std::string_view>* tokens) {
  std::string_view line;
  while (NextLine(&line)) {
    SplitTokens(line, tokens);
    if (!tokens->empty()) return true;
  }
  tokens->clear();
  return false;
}

void TextFile::RequireTokens(std::vector<std::string_view>* tokens, const std::string& what) {
  if (!NextTokens(tokens)) {
    ++line_number_;
    Fail(what + " (file ends early)");
  }
}

void TextFile::Fail(const std::string& expected, std::string_view found) const {
  ThrowFileError(name_, line_number_, expected, std::string(found));
}

double TextFile::ParseDouble(std::string_view token, const char* what) const {
  double value;
  if (!deepcap::ParseDouble(token, &value)) {
    // "nan", "inf" and values beyond the double range (1e309) are numbers to from_chars but not
    // to any format read here.
    std::string_view digits = token;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    const char* end = digits.data() + digits.size();
    const bool non_finite =
        !digits.empty() && std::from_chars(digits.data(), end, value).ptr == end;
    Fail(std::string(what) + (non_finite ? " (a finite number)" : " (a number)"), token);
  }
  return value;
}

int TextFile::ParseInt(std::string_view token, const char* what) const {
  int value;
  if (!deepcap::ParseInt(token, &value)) Fail(std::string(what) + " (an integer)", token);
  return value;
}

bool ParseDouble(std::string_view token, double* value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  auto result = std::from_chars(token.data(), end, *value);
  return !token.empty() && result.ec == std::errc() && result.ptr == end && std::isfinite(*value);
}

bool ParseInt(std::string_view token, int* value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  auto result = std::from_chars(token.data(), end, *value);
  return !token.empty() && result.ec == std::errc() && result.ptr == end;
}

}  // namespace deepcap
