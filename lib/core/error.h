// Errors raised by the library. Readers report the file, the line and what they expected, so an
// app can print one line and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace deepcap {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "FILE:LINE: expected EXPECTED[, found 'FOUND']". line <= 0 omits the line number.
std::string FormatFileError(const std::string& file, int line, const std::string& expected,
                            const std::string& found = "");

[[noreturn]] void ThrowFileError(const std::string& file, int line, const std::string& expected,
                                 const std::string& found = "");

}  // namespace deepcap
