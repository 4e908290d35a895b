#include "io/opencv_yaml.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "core/text_file.h"
#include "io/skeletool_text.h"  // FormatDouble

namespace deepcap {
namespace {

constexpr const char* kValueKinds =
    "a value: a number or string, a [list], !!opencv-matrix, or '- ' items on the next lines";

bool IsAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsKeyStart(char c) { return IsAlpha(c) || c == '_'; }
bool IsKeyChar(char c) { return IsAlpha(c) || IsDigit(c) || c == '_' || c == '-'; }
// What OpenCV's writer leaves unquoted (letters, digits, _ - ( ) / + ; and spaces), and the
// characters of numbers.
bool IsPlainChar(char c) {
  return IsAlpha(c) || IsDigit(c) || c == '_' || c == '-' || c == '+' || c == '.' || c == '(' ||
         c == ')' || c == '/' || c == ';' || c == ' ';
}

// OpenCV's parser reads a plain scalar that starts like a number (a digit; '+' or '-' before a
// digit or '.'; '.' before a letter or digit) as a number, whatever follows.
bool StartsLikeNumber(std::string_view t) {
  const char c = t[0], d = t.size() > 1 ? t[1] : '\0';
  return IsDigit(c) || ((c == '+' || c == '-') && (IsDigit(d) || d == '.')) ||
         (c == '.' && (IsAlpha(d) || IsDigit(d)));
}

// A number that OpenCV and this reader read alike. OpenCV takes the leading digits as an integer
// (strtol, base 0, cast to int) unless '.' or 'e' follows them: so no leading zeros (octal), no
// "0x" (hex), nothing beyond int32 there. Otherwise both read the decimal the same way.
bool IsPortableNumber(std::string_view t) {
  const size_t first = (t[0] == '+' || t[0] == '-') ? 1 : 0;
  size_t end = first;
  while (end < t.size() && IsDigit(t[end])) ++end;
  if (end < t.size() && (t[end] == '.' || t[end] == 'e')) {
    double value;
    return ParseDouble(t, &value);
  }
  int value;
  return end == t.size() && end > first && (t[first] != '0' || end == first + 1) &&
         ParseInt(t, &value);
}

// One line of the input, without its line end.
struct Line {
  std::string_view text;
  int number = 0;
  int indent = 0;  // leading spaces
  std::string_view Body() const { return text.substr(indent); }
  bool IsBlankOrComment() const {
    return static_cast<size_t>(indent) == text.size() || text[indent] == '#';
  }
};

class Parser {
 public:
  Parser(const std::string& name, std::string_view text) : text_(text) { file_.name = name; }

  OpenCvYamlFile Run() {
    if (text_.size() > kMaxOpenCvYamlBytes) {
      Fail(0, "a file of at most " + std::to_string(kMaxOpenCvYamlBytes >> 20) + " MiB",
           std::to_string(text_.size()) + " bytes");
    }
    CheckBytes();
    Line line;
    if (!NextLine(&line)) Fail(1, "'%YAML:1.0' (an OpenCV FileStorage YAML file)", "an empty file");
    if (!IsHeader(line.text)) {
      Fail(1, "'%YAML:1.0' on the first line (an OpenCV FileStorage YAML file)",
           std::string(line.text));
    }
    bool document_started = false;
    while (NextContentLine(&line)) {
      const std::string_view body = line.Body();
      if (line.indent != 0) {
        Fail(line.number, "a key at the start of the line ('key: value')", std::string(line.text));
      }
      if (body.substr(0, 3) == "---" && EndsLine(body, 3)) {
        if (document_started || !file_.values.empty()) {
          Fail(line.number, "one document ('---' once, before the first key)", "---");
        }
        document_started = true;
        continue;
      }
      ParseEntry(line);
    }
    return std::move(file_);
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& expected, const std::string& found = "") {
    file_.Fail(line, expected, found);
  }

  // Printable ASCII, spaces and LF or CRLF line ends only, before any parsing.
  void CheckBytes() {
    int line = 1;
    for (size_t i = 0; i < text_.size(); ++i) {
      const unsigned char byte = static_cast<unsigned char>(text_[i]);
      if (byte == '\n') {
        ++line;
      } else if (byte == '\t') {
        Fail(line, "spaces for indentation and separation (YAML has no tabs)", "a tab");
      } else if (byte == '\r' && i + 1 < text_.size() && text_[i + 1] == '\n') {
        // CRLF
      } else if (byte < 0x20 || byte >= 0x7f) {
        char found[16];
        std::snprintf(found, sizeof(found), "byte 0x%02X", byte);
        Fail(line, "an ASCII text file (OpenCV FileStorage YAML)", found);
      }
    }
  }

  static bool IsHeader(std::string_view text) {
    if (text.substr(0, 5) != "%YAML" || text.size() < 9) return false;
    if ((text[5] != ':' && text[5] != ' ') || text[6] != '1' || text[7] != '.') return false;
    size_t i = 8;
    if (!IsDigit(text[i])) return false;
    while (i < text.size() && IsDigit(text[i])) ++i;
    return EndsLine(text, i);
  }

  // True when only spaces and a comment follow position `i` of `body`.
  static bool EndsLine(std::string_view body, size_t i) {
    while (i < body.size() && body[i] == ' ') ++i;
    return i == body.size() || (body[i] == '#' && (i == 0 || body[i - 1] == ' '));
  }

  bool NextLine(Line* line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    size_t stop = end;
    if (stop > pos_ && text_[stop - 1] == '\r') --stop;
    line->text = text_.substr(pos_, stop - pos_);
    line->number = ++line_number_;
    line->indent = 0;
    while (static_cast<size_t>(line->indent) < line->text.size() && line->text[line->indent] == ' ')
      ++line->indent;
    pos_ = end + 1;
    return true;
  }

  // The next line with content (not blank, not only a comment).
  bool NextContentLine(Line* line) {
    while (NextLine(line)) {
      if (!line->IsBlankOrComment()) return true;
    }
    return false;
  }

  // Looks at the next line with content without consuming it. Each line is looked at a bounded
  // number of times, so the parse stays linear.
  bool PeekContentLine(Line* line) {
    const size_t pos = pos_;
    const int number = line_number_;
    const bool found = NextContentLine(line);
    pos_ = pos;
    line_number_ = number;
    return found;
  }

  void ExpectLineEnd(const Line& line, std::string_view body, size_t i, const std::string& what) {
    if (!EndsLine(body, i)) {
      while (body[i] == ' ') ++i;
      Fail(line.number, "the end of the line (or ' # comment') after " + what,
           std::string(body.substr(i)));
    }
  }

  // A scalar starting at body[*i] (not a space); *i is left after it. In a flow list, ',' and
  // ']' end a plain scalar (they are not plain characters anyway). A plain scalar that starts
  // like a number must be a portable one unless the caller checks it (`numbers_checked`).
  OpenCvYamlScalar ParseScalar(const Line& line, std::string_view body, size_t* i,
                               const std::string& what, bool numbers_checked = false) {
    OpenCvYamlScalar scalar;
    scalar.line = line.number;
    const char first = body[*i];
    if (first == '"' || first == '\'') {
      scalar.quoted = true;
      size_t j = *i + 1;
      while (true) {
        if (j >= body.size()) {
          Fail(line.number,
               "a closing " + std::string(1, first) + " of " + what +
                   " on its line (strings end on the line they begin)",
               std::string(body.substr(*i)));
        }
        const char c = body[j];
        if (c == first) {
          // '' is a quote inside a single-quoted string (YAML).
          if (first == '\'' && j + 1 < body.size() && body[j + 1] == '\'') {
            scalar.text += '\'';
            j += 2;
            continue;
          }
          break;
        }
        if (c == '\\' && first == '"') {
          // The escapes OpenCV's writer emits for printable text and the usual control ones.
          const char e = j + 1 < body.size() ? body[j + 1] : '\0';
          const char* escapes = "\\\"'nrt";
          const char* replaced = "\\\"'\n\r\t";
          const char* hit = e == '\0' ? nullptr : std::char_traits<char>::find(escapes, 6, e);
          if (hit == nullptr) {
            Fail(line.number, "an escape \\\\, \\\", \\', \\n, \\r or \\t in " + what,
                 std::string(body.substr(j, 2)));
          }
          scalar.text += replaced[hit - escapes];
          j += 2;
          continue;
        }
        scalar.text += c;
        ++j;
      }
      *i = j + 1;
      return scalar;
    }
    size_t j = *i;
    while (j < body.size() && IsPlainChar(body[j])) ++j;
    size_t end = j;
    while (end > *i && body[end - 1] == ' ') --end;
    scalar.text = std::string(body.substr(*i, end - *i));
    const bool number = !scalar.text.empty() && StartsLikeNumber(scalar.text);
    // OpenCV reads "-x" (and "- x") as a list of "x": a word must not start with '-'.
    if (scalar.text.empty() || (scalar.text[0] == '-' && !number)) {
      Fail(line.number,
           what + " (a number, a plain word not starting with '-', or a quoted string)",
           std::string(body.substr(*i)));
    }
    if (!number && j < body.size() && body[j] == '#' && body[j - 1] == ' ') {
      Fail(line.number,
           what +
               " without a comment after it (OpenCV reads ' # ...' after an unquoted word as "
               "part of the word; quote it)",
           std::string(body.substr(*i)));
    }
    if (!numbers_checked && number && !IsPortableNumber(scalar.text)) {
      Fail(line.number,
           what +
               " (a finite number: OpenCV reads plain scalars that start with a digit, '+', "
               "'-' or '.' as numbers; quote strings)",
           scalar.text);
    }
    *i = end;
    return scalar;
  }

  // A flow list "[ a, b, ... ]" starting at body[*i] == '['; it may continue on the following
  // lines, indented at least 2 more than `owner_indent` (OpenCV's rule). Calls on_item for each
  // scalar; `line` and `body` end on the line of the closing ']', *i after it.
  template <typename OnItem>
  void ParseFlowList(Line* line, std::string_view* body, size_t* i, int owner_indent,
                     const std::string& what, bool numbers_checked, OnItem on_item) {
    const int begun = line->number;
    const std::string item_what = "a value in " + what;
    const std::string closing =
        "',' or ']' in " + what + " (begun on line " + std::to_string(begun) + ")";
    bool expect_value = true;
    bool empty = true;
    size_t j = *i + 1;
    while (true) {
      while (j < body->size() && (*body)[j] == ' ') ++j;
      if (j == body->size() || ((*body)[j] == '#' && (*body)[j - 1] == ' ')) {
        // The list goes on on the next line with content.
        if (!NextContentLine(line)) {
          Fail(begun, "']' closing " + what + " begun on this line", "end of file");
        }
        if (line->indent < owner_indent + 2) {
          Fail(line->number,
               "the rest of " + what + " (begun on line " + std::to_string(begun) +
                   ") on lines indented at least 2 more than its key, and a closing ']'",
               std::string(line->text));
        }
        *body = line->text;
        j = line->indent;
        continue;
      }
      const char c = (*body)[j];
      if (expect_value) {
        if (c == ']' && empty) break;
        if (c == '[' || c == '{') {
          Fail(line->number,
               "scalars in " + what + " (nested lists and mappings are outside the subset)",
               std::string(body->substr(j)));
        }
        if (c != '"' && c != '\'' && !IsPlainChar(c)) {
          Fail(line->number, item_what, std::string(body->substr(j)));
        }
        on_item(ParseScalar(*line, *body, &j, item_what, numbers_checked));
        expect_value = false;
        empty = false;
      } else if (c == ',') {
        expect_value = true;
        ++j;
      } else if (c == ']') {
        break;
      } else {
        Fail(line->number, closing, std::string(body->substr(j)));
      }
    }
    *i = j + 1;
  }

  void ParseEntry(Line line) {
    std::string_view body = line.Body();
    size_t i = 0;
    if (!IsKeyStart(body[0])) {
      Fail(line.number, "a key ('key: value'; keys of letters, digits, '_' and '-')",
           std::string(body));
    }
    while (i < body.size() && IsKeyChar(body[i])) ++i;
    if (i >= body.size() || body[i] != ':') {
      Fail(line.number,
           "':' after the key '" + std::string(body.substr(0, i)) +
               "' (keys of letters, digits, '_' and '-')",
           std::string(body.substr(i)));
    }
    const std::string key(body.substr(0, i));
    ++i;
    if (i < body.size() && body[i] != ' ') {
      Fail(line.number, "a space after '" + key + ":'", std::string(body.substr(i)));
    }
    const auto previous = file_.values.find(key);
    if (previous != file_.values.end()) {
      Fail(line.number,
           "each key once (first '" + key + "' on line " + std::to_string(previous->second.line) +
               ")",
           key + " again");
    }
    if (static_cast<int>(file_.values.size()) >= kMaxOpenCvYamlKeys) {
      Fail(line.number, "at most " + std::to_string(kMaxOpenCvYamlKeys) + " keys", key);
    }
    OpenCvYamlValue value;
    value.line = line.number;
    while (i < body.size() && body[i] == ' ') ++i;
    const std::string what = "'" + key + "'";
    if (EndsLine(body, i)) {
      ParseBlockList(line, key, &value);
    } else if (body.substr(i, 15) == "!!opencv-matrix") {
      ExpectLineEnd(line, body, i + 15, "'!!opencv-matrix'");
      value.kind = OpenCvYamlValue::Kind::kMatrix;
      ParseMatrix(line, key, &value.matrix);
    } else if (body[i] == '[') {
      value.kind = OpenCvYamlValue::Kind::kList;
      ParseFlowList(&line, &body, &i, 0, "the list " + what, false,
                    [&](OpenCvYamlScalar item) { AddListItem(item, key, &value.list); });
      ExpectLineEnd(line, body, i, "the list " + what);
    } else if (body[i] == '"' || body[i] == '\'' || IsPlainChar(body[i])) {
      value.kind = OpenCvYamlValue::Kind::kScalar;
      value.scalar = ParseScalar(line, body, &i, "the value of " + what);
      ExpectLineEnd(line, body, i, "the value of " + what);
    } else {
      Fail(line.number, std::string(kValueKinds) + " after '" + key + ":'",
           std::string(body.substr(i)));
    }
    file_.values.emplace(key, std::move(value));
  }

  void AddListItem(OpenCvYamlScalar item, const std::string& key,
                   std::vector<OpenCvYamlScalar>* list) {
    if (static_cast<int>(list->size()) >= kMaxOpenCvYamlValues) {
      Fail(item.line,
           "at most " + std::to_string(kMaxOpenCvYamlValues) + " items in '" + key + "'");
    }
    list->push_back(std::move(item));
  }

  // "key:" with nothing after it: '- ' items on the next lines, all equally indented.
  void ParseBlockList(const Line& key_line, const std::string& key, OpenCvYamlValue* value) {
    value->kind = OpenCvYamlValue::Kind::kList;
    const auto is_item = [](const Line& l) {
      const std::string_view b = l.Body();
      return b[0] == '-' && (b.size() == 1 || b[1] == ' ');
    };
    Line line;
    if (!PeekContentLine(&line) || (line.indent == 0 && !is_item(line))) {
      Fail(key_line.number, std::string(kValueKinds) + " after '" + key + ":'", "nothing");
    }
    if (line.indent == 0) {
      Fail(line.number,
           "the '- ' items of '" + key +
               "' indented (OpenCV refuses them at the "
               "key's indentation)",
           std::string(line.text));
    }
    if (!is_item(line)) {
      Fail(line.number,
           "'- ' items of the list '" + key + "' (nested mappings are outside the subset)",
           std::string(line.text));
    }
    const int indent = line.indent;
    const std::string item_what = "an item of '" + key + "'";
    while (PeekContentLine(&line) && line.indent == indent && is_item(line)) {
      NextContentLine(&line);
      const std::string_view body = line.text;
      size_t i = indent + 1;
      while (i < body.size() && body[i] == ' ') ++i;
      if (EndsLine(body, i)) Fail(line.number, "a value after '- ' in '" + key + "'");
      if (!IsPlainChar(body[i]) && body[i] != '"' && body[i] != '\'') {
        Fail(
            line.number,
            item_what + " as a number or string (nested lists and mappings are outside the subset)",
            std::string(body.substr(i)));
      }
      OpenCvYamlScalar item = ParseScalar(line, body, &i, item_what);
      ExpectLineEnd(line, body, i,
                    item_what + " (nested lists and mappings are outside the subset)");
      AddListItem(std::move(item), key, &value->list);
    }
    if (PeekContentLine(&line) && (line.indent > 0 || is_item(line))) {
      Fail(line.number,
           "'- ' items of '" + key + "' indented as the first (" + std::to_string(indent) +
               " spaces), or a key at the start of the line (nested mappings are outside the "
               "subset)",
           std::string(line.text));
    }
  }

  // The lines under "key: !!opencv-matrix": rows, cols, dt, data, each once, equally indented.
  void ParseMatrix(const Line& key_line, const std::string& key, OpenCvYamlMatrix* matrix) {
    const std::string what = "the opencv-matrix '" + key + "'";
    int lines[4] = {0, 0, 0, 0};  // rows, cols, dt, data: where each was given
    const char* names[4] = {"rows", "cols", "dt", "data"};
    std::string dt;
    int indent = -1;
    Line line;
    while (PeekContentLine(&line) && line.indent > 0) {
      NextContentLine(&line);
      if (indent < 0) indent = line.indent;
      if (line.indent != indent) {
        Fail(line.number,
             "'rows', 'cols', 'dt' and 'data' of " + what + " indented as the first (" +
                 std::to_string(indent) + " spaces)",
             std::string(line.text));
      }
      std::string_view body = line.text;
      size_t i = indent;
      while (i < body.size() && IsAlpha(body[i])) ++i;
      const std::string_view name = body.substr(indent, i - indent);
      int field = 0;
      while (field < 4 && name != names[field]) ++field;
      if (field == 4 || i >= body.size() || body[i] != ':') {
        Fail(line.number, "'rows:', 'cols:', 'dt:' or 'data:' in " + what,
             std::string(body.substr(indent)));
      }
      if (lines[field] != 0) {
        Fail(line.number,
             std::string("'") + names[field] + "' once in " + what + " (first on line " +
                 std::to_string(lines[field]) + ")",
             std::string(body.substr(indent)));
      }
      lines[field] = line.number;
      ++i;
      const std::string field_what = std::string("'") + names[field] + "' of " + what;
      if (i < body.size() && body[i] != ' ') {
        Fail(line.number, "a space after '" + std::string(names[field]) + ":'",
             std::string(body.substr(i)));
      }
      while (i < body.size() && body[i] == ' ') ++i;
      if (EndsLine(body, i)) Fail(line.number, field_what + " on its line", "nothing");
      if (field == 3) {
        if (body[i] != '[') {
          Fail(line.number, field_what + " as a [list] of numbers", std::string(body.substr(i)));
        }
        matrix->data_line = line.number;
        ParseFlowList(
            &line, &body, &i, indent, field_what, true, [&](const OpenCvYamlScalar& item) {
              double v;
              if (item.quoted || !IsPortableNumber(item.text) || !ParseDouble(item.text, &v)) {
                Fail(item.line, "finite numbers in " + field_what,
                     item.quoted ? "\"" + item.text + "\"" : item.text);
              }
              if (static_cast<int>(matrix->data.size()) >= kMaxOpenCvYamlValues) {
                Fail(item.line, "at most " + std::to_string(kMaxOpenCvYamlValues) + " values in " +
                                    field_what);
              }
              matrix->data.push_back(v);
            });
        ExpectLineEnd(line, body, i, field_what);
        continue;
      }
      if (body[i] != '"' && body[i] != '\'' && !IsPlainChar(body[i])) {
        Fail(line.number, field_what + " as a number or string", std::string(body.substr(i)));
      }
      // rows and cols are checked as integers below; dt "3u" must be quoted as OpenCV writes it.
      const OpenCvYamlScalar scalar = ParseScalar(line, body, &i, field_what, field != 2);
      ExpectLineEnd(line, body, i, field_what);
      if (field == 2) {
        dt = scalar.text;
        ParseDt(line, field_what, dt, matrix);
      } else {
        int n;
        if (scalar.quoted || !IsPortableNumber(scalar.text) || !ParseInt(scalar.text, &n) ||
            n < 0 || n > kMaxOpenCvYamlValues) {
          Fail(line.number,
               field_what + " as an integer from 0 to " + std::to_string(kMaxOpenCvYamlValues),
               scalar.text);
        }
        (field == 0 ? matrix->rows : matrix->cols) = n;
      }
    }
    if (indent < 0) {
      Fail(key_line.number,
           "'rows', 'cols', 'dt' and 'data' of " + what + " on the lines below, indented");
    }
    for (int field = 0; field < 4; ++field) {
      if (lines[field] == 0) {
        Fail(key_line.number, "'rows', 'cols', 'dt' and 'data' in " + what,
             std::string("no '") + names[field] + "'");
      }
    }
    const int64_t count = int64_t{matrix->rows} * matrix->cols * matrix->channels;
    if (count != static_cast<int64_t>(matrix->data.size())) {
      Fail(matrix->data_line,
           "'data' of " + what + " with rows x cols" + (matrix->channels > 1 ? " x channels" : "") +
               " = " + std::to_string(count) + " values",
           std::to_string(matrix->data.size()) + " values");
    }
    CheckDepthRange(what, *matrix);
  }

  // dt: an optional channel count (1-512, OpenCV's limit) and one of OpenCV's type letters.
  void ParseDt(const Line& line, const std::string& what, const std::string& dt,
               OpenCvYamlMatrix* matrix) {
    size_t i = 0;
    int channels = 0;
    while (i < dt.size() && IsDigit(dt[i]) && channels <= 512)
      channels = channels * 10 + (dt[i++] - '0');
    const std::string_view letters = "ucwsifdh";
    if (i + 1 != dt.size() || letters.find(dt[i]) == std::string_view::npos ||
        (i > 0 && (channels < 1 || channels > 512))) {
      Fail(line.number, what + " as a type: [channels] and one of u c w s i f d h", dt);
    }
    matrix->channels = i > 0 ? channels : 1;
    matrix->depth = dt[i];
  }

  // Values that the type cannot hold (a fraction for an integer type, beyond its range).
  void CheckDepthRange(const std::string& what, const OpenCvYamlMatrix& matrix) {
    double lo = -3.4028234663852886e38, hi = 3.4028234663852886e38;
    bool integer = true;
    switch (matrix.depth) {
      case 'u':
        lo = 0, hi = 255;
        break;
      case 'c':
        lo = -128, hi = 127;
        break;
      case 'w':
        lo = 0, hi = 65535;
        break;
      case 's':
        lo = -32768, hi = 32767;
        break;
      case 'i':
        lo = -2147483648.0, hi = 2147483647.0;
        break;
      case 'h':
        lo = -65504, hi = 65504, integer = false;
        break;
      case 'f':
        integer = false;
        break;
      default:
        return;  // d: every finite double
    }
    for (const double v : matrix.data) {
      if (v < lo || v > hi || (integer && std::floor(v) != v)) {
        Fail(matrix.data_line,
             std::string("values of type '") + matrix.depth + "' in 'data' of " + what,
             FormatDouble(v));
      }
    }
  }

  std::string_view text_;
  size_t pos_ = 0;
  int line_number_ = 0;
  OpenCvYamlFile file_;
};

}  // namespace

const char* DescribeKind(OpenCvYamlValue::Kind kind) {
  switch (kind) {
    case OpenCvYamlValue::Kind::kScalar:
      return "a scalar";
    case OpenCvYamlValue::Kind::kList:
      return "a list";
    case OpenCvYamlValue::Kind::kMatrix:
      return "an opencv-matrix";
  }
  return "a value";
}

const OpenCvYamlValue* OpenCvYamlFile::Find(const std::string& key) const {
  const auto it = values.find(key);
  return it == values.end() ? nullptr : &it->second;
}

double OpenCvYamlFile::Number(const OpenCvYamlScalar& scalar, const std::string& what) const {
  double value;
  if (scalar.quoted || !ParseDouble(scalar.text, &value)) {
    Fail(scalar.line, what + " (a finite number)",
         scalar.quoted ? "\"" + scalar.text + "\"" : scalar.text);
  }
  return value;
}

void OpenCvYamlFile::Fail(int line, const std::string& expected, const std::string& found) const {
  ThrowFileError(name, line, expected, found);
}

OpenCvYamlFile ParseOpenCvYaml(const std::string& name, std::string_view text) {
  return Parser(name, text).Run();
}

OpenCvYamlFile ReadOpenCvYaml(const std::string& path) {
  std::error_code error;
  const uintmax_t size = std::filesystem::file_size(path, error);
  if (!error && size > kMaxOpenCvYamlBytes) {
    ThrowFileError(path, 0,
                   "a file of at most " + std::to_string(kMaxOpenCvYamlBytes >> 20) + " MiB",
                   std::to_string(size) + " bytes");
  }
  return ParseOpenCvYaml(path, ReadFileToString(path));
}

}  // namespace deepcap
