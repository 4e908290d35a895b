#include "core/error.h"

#include <cstdio>

namespace deepcap {

std::string PrintableExcerpt(std::string_view text, size_t max_chars) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02X", c);
      out += escaped;
    }
  }
  return out;
}

std::string FormatFileError(const std::string& file, int line, const std::string& expected,
                            const std::string& found) {
  std::string message = file;
  if (line > 0) message += ":" + std::to_string(line);
  message += ": expected " + PrintableExcerpt(expected, 300);
  if (!found.empty()) message += ", found '" + PrintableExcerpt(found, 60) + "'";
  return message;
}

void ThrowFileError(const std::string& file, int line, const std::string& expected,
                    const std::string& found) {
  throw Error(FormatFileError(file, line, expected, found));
}

}  // namespace deepcap
