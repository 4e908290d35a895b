#include "io/json_util.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"

namespace deepcap {

nlohmann::json ParseJson(const std::string& name, const std::string& contents) {
  try {
    return nlohmann::json::parse(contents);
  } catch (const nlohmann::json::parse_error& e) {
    // Turn nlohmann's byte offset into a line number.
    int line = 1;
    const size_t end = std::min<size_t>(e.byte, contents.size());
    for (size_t i = 0; i + 1 < end; ++i) line += contents[i] == '\n';
    ThrowFileError(name, line, "valid JSON", e.what());
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  return ParseJson(path, ReadFileToString(path));
}

void WriteJsonFile(const std::string& path, const nlohmann::json& value, int indent) {
  WriteStringAtomically(path, value.dump(indent) + "\n");
}

}  // namespace deepcap
