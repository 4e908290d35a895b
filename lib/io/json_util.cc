#include "io/json_util.h"

#include <algorithm>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"

namespace deepcap {
namespace {

int LineAt(const std::string& contents, size_t byte) {
  const size_t end = std::min(byte, contents.size());
  return 1 + static_cast<int>(std::count(contents.begin(), contents.begin() + end, '\n'));
}

// Refuses nesting deeper than kMaxJsonDepth before nlohmann builds the value: brackets outside
// strings are counted, so the line of the first bracket too deep can be named.
void CheckNesting(const std::string& name, const std::string& contents) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < contents.size(); ++i) {
    const char c = contents[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        ThrowFileError(name, LineAt(contents, i),
                       "JSON nested at most " + std::to_string(kMaxJsonDepth) + " deep",
                       std::string(1, c) + " at depth " + std::to_string(depth));
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// A SAX pass that only records where parsing fails: nlohmann's exceptions other than parse_error
// (out_of_range 406 for 1e309) carry no position.
class ErrorLocator : public nlohmann::json_sax<nlohmann::json> {
 public:
  size_t position = 0;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t at, const std::string&,
                   const nlohmann::detail::exception&) override {
    position = at;
    return false;
  }
};

// nlohmann's message without its "[json.exception.NAME.ID] " prefix.
std::string WithoutPrefix(const std::string& what) {
  if (!what.empty() && what[0] == '[') {
    const size_t close = what.find("] ");
    if (close != std::string::npos) return what.substr(close + 2);
  }
  return what;
}

void AppendBounded(const nlohmann::json& value, size_t budget, int depth, std::string* out) {
  if (out->size() > budget) return;
  const auto text = [](const nlohmann::json& v) {
    return v.dump(-1, ' ', /*ensure_ascii=*/true, nlohmann::json::error_handler_t::replace);
  };
  if (value.is_array() || value.is_object()) {
    const bool array = value.is_array();
    if (depth >= 8) {
      *out += array ? "[...]" : "{...}";
      return;
    }
    *out += array ? '[' : '{';
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (out->size() > budget) return;
      if (!first) *out += ',';
      first = false;
      if (!array) *out += text(nlohmann::json(it.key().substr(0, budget))) + ':';
      AppendBounded(*it, budget, depth + 1, out);
    }
    *out += array ? ']' : '}';
  } else if (value.is_string()) {
    *out += text(nlohmann::json(value.get_ref<const std::string&>().substr(0, budget)));
  } else {
    *out += text(value);
  }
}

}  // namespace

nlohmann::json ParseJson(const std::string& name, const std::string& contents) {
  CheckNesting(name, contents);
  try {
    return nlohmann::json::parse(contents);
  } catch (const nlohmann::json::exception& e) {
    size_t byte = 0;
    if (const auto* parse_error = dynamic_cast<const nlohmann::json::parse_error*>(&e)) {
      byte = parse_error->byte;
    } else {
      ErrorLocator locator;
      nlohmann::json::sax_parse(contents, &locator);
      byte = locator.position;
    }
    // nlohmann's byte is one past the offending character.
    ThrowFileError(name, LineAt(contents, byte > 0 ? byte - 1 : 0),
                   "valid JSON (" + PrintableExcerpt(WithoutPrefix(e.what()), 160) + ")");
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  return ParseJson(path, ReadFileToString(path));
}

std::string DescribeJson(const nlohmann::json& value, size_t max_chars) {
  std::string out;
  AppendBounded(value, max_chars, 0, &out);
  return PrintableExcerpt(out, max_chars);
}

void ThrowJsonValueError(const std::string& name, const nlohmann::json::exception& e) {
  ThrowFileError(
      name, 0,
      "JSON of the documented types (" + PrintableExcerpt(WithoutPrefix(e.what()), 160) + ")");
}

void WriteJsonFile(const std::string& path, const nlohmann::json& value, int indent) {
  WriteStringAtomically(path, value.dump(indent) + "\n");
}

}  // namespace deepcap
