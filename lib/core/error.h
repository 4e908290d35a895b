// Errors raised by the library. Readers report the file, the line and what they expected, so an
// app can print one line and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace deepcap {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `text` for an error message: bytes outside printable ASCII written as \xNN, and cut to about
// `max_chars` with "..." (so a binary or huge input never makes a binary or huge message).
std::string PrintableExcerpt(std::string_view text, size_t max_chars = 60);

// "FILE:LINE: expected EXPECTED[, found 'FOUND']". line <= 0 omits the line number. FOUND goes
// through PrintableExcerpt (60 characters), EXPECTED too (300: it may quote names from the file).
std::string FormatFileError(const std::string& file, int line, const std::string& expected,
                            const std::string& found = "");

[[noreturn]] void ThrowFileError(const std::string& file, int line, const std::string& expected,
                                 const std::string& found = "");

}  // namespace deepcap
