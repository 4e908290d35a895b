#include "core/error.h"

namespace deepcap {

std::string FormatFileError(const std::string& file, int line, const std::string& expected,
                            const std::string& found) {
  std::string message = file;
  if (line > 0) message += ":" + std::to_string(line);
  message += ": expected " + expected;
  if (!found.empty()) {
    constexpr size_t kMaxFound = 60;
    message +=
        ", found '" + (found.size() > kMaxFound ? found.substr(0, kMaxFound) + "..." : found) + "'";
  }
  return message;
}

void ThrowFileError(const std::string& file, int line, const std::string& expected,
                    const std::string& found) {
  throw Error(FormatFileError(file, line, expected, found));
}

}  // namespace deepcap
