// Line-oriented reading of text formats (Skeletool, BVH, OBJ): the whole file in memory, CRLF or
// LF line ends, tokens split on spaces and tabs, numbers parsed with std::from_chars. Every
// failure names the file and the line.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace deepcap {

// Reads a whole file; throws Error naming the file when it cannot be opened.
std::string ReadFileToString(const std::string& path);

// Splits on spaces and tabs (and a trailing '\r'); empty tokens are dropped.
void SplitTokens(std::string_view line, std::vector<std::string_view>* tokens);

class TextFile {
 public:
  // Reads `path` into memory; throws Error when it cannot be opened.
  explicit TextFile(const std::string& path);
  // Wraps text already in memory; `name` is used in error messages.
  TextFile(std::string name, std::string contents);

  // Advances to the next line (without its line end). Returns false at end of file.
  bool NextLine(std::string_view* line);
  // Advances to the next line that has at least one token; false at end of file.
  bool NextTokens(std::vector<std::string_view>* tokens);
  // Like NextTokens, but throws "expected <what>" at end of file.
  void RequireTokens(std::vector<std::string_view>* tokens, const std::string& what);

  const std::string& name() const { return name_; }
  int line_number() const { return line_number_; }

  // Throw an Error at the current line.
  [[noreturn]] void Fail(const std::string& expected, std::string_view found = {}) const;

  double ParseDouble(std::string_view token, const char* what) const;
  int ParseInt(std::string_view token, const char* what) const;

 private:
  std::string name_;
  std::string contents_;
  size_t pos_ = 0;
  int line_number_ = 0;
};

// Number parsing without a file context; false when `token` is not entirely a number. ParseDouble
// (and TextFile::ParseDouble) also refuse non-finite values: "nan", "inf", and 1e309 (out of
// range).
bool ParseDouble(std::string_view token, double* value);
bool ParseInt(std::string_view token, int* value);

}  // namespace deepcap
