#include "io/x_text_check.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/text_file.h"

namespace deepcap {
namespace {

constexpr size_t kHeaderSize = 16;  // "xof 0303txt 0032"
constexpr size_t kMaxDepth = 1000;

bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}
bool IsDelimiter(char c) { return c == ';' || c == ',' || c == '{' || c == '}'; }

// assimp's text tokenizer (XFileParser::GetNextToken): blanks and comments ('#' or '//' to the
// end of the line, where a token would start) separate tokens; ';', ',', '{' and '}' are tokens of
// their own; anything else runs to the next blank or delimiter.
class XTokens {
 public:
  XTokens(const std::string& name, std::string_view text) : name_(name), text_(text) {
    pos_ = kHeaderSize;
  }

  std::string_view Next() {
    SkipBlanks();
    line_ = next_line_;
    if (pos_ >= text_.size()) return {};
    const size_t start = pos_;
    if (IsDelimiter(text_[pos_])) return text_.substr(pos_++, 1);
    while (pos_ < text_.size() && !IsBlank(text_[pos_]) && !IsDelimiter(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }

  // The token `ahead` tokens on (1: the next one), without consuming anything.
  std::string_view Peek(int ahead) {
    const size_t pos = pos_;
    const int line = line_, next_line = next_line_;
    std::string_view token;
    for (int i = 0; i < ahead; ++i) token = Next();
    pos_ = pos;
    line_ = line;
    next_line_ = next_line;
    return token;
  }

  // A quoted string as assimp reads SkinWeights' node name: '"', anything but '"', then '";'.
  void String(std::string_view what) {
    SkipBlanks();
    line_ = next_line_;
    if (pos_ >= text_.size() || text_[pos_] != '"')
      Fail(std::string(what) + " (a quoted string)", Next());
    const size_t close = text_.find('"', pos_ + 1);
    if (close == std::string_view::npos) Fail(std::string(what) + " (a quoted string)", {});
    for (size_t i = pos_; i < close; ++i) next_line_ += text_[i] == '\n';
    pos_ = close + 1;
    if (pos_ >= text_.size() || text_[pos_] != ';') Fail("';' after " + std::string(what), Next());
    ++pos_;
  }

  // EXPECTED at the last token's line; an empty FOUND means the file ended.
  [[noreturn]] void Fail(const std::string& expected, std::string_view found) const {
    if (found.empty()) ThrowFileError(name_, line_, expected + " (file ends early)");
    ThrowFileError(name_, line_, expected, std::string(found));
  }

  void Expect(std::string_view token, std::string_view where) {
    const std::string_view found = Next();
    if (found != token) Fail("'" + std::string(token) + "' " + std::string(where), found);
  }

  // An unsigned 32-bit integer (assimp's DWORD), written without a sign. `annotate` adds the
  // range to WHAT in the error.
  uint32_t Dword(std::string_view what, bool annotate = true) {
    const std::string_view token = Next();
    uint64_t value = 0;
    const char* end = token.data() + token.size();
    const auto result = std::from_chars(token.data(), end, value);
    bool digits = !token.empty();
    for (char c : token) digits &= c >= '0' && c <= '9';
    if (!digits || result.ec != std::errc() || result.ptr != end ||
        value > std::numeric_limits<uint32_t>::max())
      Fail(std::string(what) + (annotate ? " (an integer in 0..4294967295)" : ""), token);
    return static_cast<uint32_t>(value);
  }

  // A finite number that fits assimp's single-precision floats.
  void Float(std::string_view what) {
    std::string_view token = Next();
    const std::string_view found = token;
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    double value = 0;
    const char* end = token.data() + token.size();
    const auto result = std::from_chars(token.data(), end, value);
    if (token.empty() || result.ec != std::errc() || result.ptr != end || !std::isfinite(value) ||
        std::abs(value) > std::numeric_limits<float>::max())
      Fail(std::string(what) + " (a finite single-precision number)", found);
  }

  int line() const { return line_; }

 private:
  void SkipBlanks() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (IsBlank(c)) {
        next_line_ += c == '\n';
        ++pos_;
      } else if (c == '#' || (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/')) {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  const std::string& name_;
  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;       // of the last token read
  int next_line_ = 1;  // at pos_
};

std::string Count(uint32_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// The separator after element `i` of an `n`-element array: ',' between elements, ';' after the
// last. A count that disagrees with the elements shows here.
void ArraySeparator(XTokens* in, uint32_t i, uint32_t n, const char* one, const char* many,
                    const std::string& count) {
  const std::string_view found = in->Next();
  if (i + 1 < n && found != ",")
    in->Fail("',' and " + std::string(one) + " " + std::to_string(i + 1) + " of the " +
                 Count(n, one, many) + " " + count + " gives",
             found);
  if (i + 1 == n && found != ";")
    in->Fail("';' after the last of the " + Count(n, one, many) + " " + count + " gives", found);
}

// n vectors of `size` values, each value ending in ';' ("x;y;z;," ... "x;y;z;;").
void Vectors(XTokens* in, uint32_t n, int size, const char* one, const char* many,
             const std::string& count) {
  const std::string value = std::string("a ") + one + " value", after = "after " + value;
  for (uint32_t i = 0; i < n; ++i) {
    for (int k = 0; k < size; ++k) {
      in->Float(value);
      in->Expect(";", after);
    }
    ArraySeparator(in, i, n, one, many, count);
  }
}

// n faces "k;i1,...,ik;" with 3 <= k and every index below `limit`.
void Faces(XTokens* in, uint32_t n, uint32_t limit, const char* index_what) {
  const std::string range = std::string("a ") + index_what + " in 0.." +
                            (limit == 0 ? std::string("-1 (there are none)")
                                        : std::to_string(static_cast<uint64_t>(limit) - 1));
  for (uint32_t f = 0; f < n; ++f) {
    const uint32_t k = in->Dword("a face corner count");
    if (k < 3) in->Fail("a face with at least 3 corners", std::to_string(k));
    in->Expect(";", "after a face corner count");
    for (uint32_t j = 0; j < k; ++j) {
      const uint32_t index = in->Dword(range, /*annotate=*/false);
      if (index >= limit) in->Fail(range, std::to_string(index));
      ArraySeparator(in, j, k, "index", "indices", "the face's corner count");
    }
    ArraySeparator(in, f, n, "face", "faces", "the face count");
  }
}

void Matrix(XTokens* in, const char* what) {
  const std::string value = std::string("a ") + what + " value";
  for (uint32_t i = 0; i < 16; ++i) {
    in->Float(value);
    ArraySeparator(in, i, 16, "matrix value", "matrix values", "a 4x4 matrix");
  }
  in->Expect(";", std::string("after the ") + what);
}

struct Open {
  std::string_view type;
  int line;
  int64_t mesh_vertices;  // a Mesh's vertex count, else -1
};

}  // namespace

bool IsTextXFile(std::string_view contents) {
  return contents.size() >= kHeaderSize && contents.substr(0, 4) == "xof " &&
         contents.substr(8, 4) == "txt ";
}

void CheckXText(const std::string& name, std::string_view contents) {
  if (!IsTextXFile(contents))
    ThrowFileError(name, 1, "a text .X header ('xof 0303txt 0032')",
                   std::string(contents.substr(0, kHeaderSize)));
  XTokens in(name, contents);
  std::vector<Open> open;
  while (true) {
    const std::string_view token = in.Next();
    if (token.empty()) break;
    if (token == "{") {  // a reference "{ name }" or an object without a type
      if (open.size() >= kMaxDepth)
        in.Fail("data objects nested at most " + std::to_string(kMaxDepth) + " deep", token);
      open.push_back({"{", in.line(), -1});
      continue;
    }
    if (token == "}") {
      if (open.empty()) in.Fail("a data object or the end of the file", token);
      open.pop_back();
      continue;
    }
    if (IsDelimiter(token[0])) continue;  // ';' and ',' between values of other objects
    // "TYPE {" or "TYPE NAME {" opens an object, as assimp's readHeadOfDataObject reads it;
    // any other word is a value of an object this check does not read.
    if (in.Peek(1) == "{") {
      in.Next();
    } else if (in.Peek(2) == "{") {
      in.Next();
      in.Next();
    } else {
      continue;
    }
    const int line = in.line();
    if (token == "template") {  // assimp reads a template up to its first '}'
      while (true) {
        const std::string_view t = in.Next();
        if (t.empty())
          in.Fail("'}' closing the template opened on line " + std::to_string(line), t);
        if (t == "}") break;
      }
      continue;
    }
    if (open.size() >= kMaxDepth)
      in.Fail("data objects nested at most " + std::to_string(kMaxDepth) + " deep", token);
    if (token == "Mesh") {
      const uint32_t vertices = in.Dword("a Mesh vertex count");
      in.Expect(";", "after the vertex count");
      Vectors(&in, vertices, 3, "vertex", "vertices", "the vertex count");
      const uint32_t faces = in.Dword("a Mesh face count");
      in.Expect(";", "after the face count");
      Faces(&in, faces, vertices, "vertex index");
      open.push_back({token, line, vertices});  // normals, texcoords, skin weights follow
      continue;
    }
    if (token == "MeshNormals") {
      const uint32_t normals = in.Dword("a normal count");
      in.Expect(";", "after the normal count");
      Vectors(&in, normals, 3, "normal", "normals", "the normal count");
      const uint32_t faces = in.Dword("a normal face count");
      in.Expect(";", "after the normal face count");
      Faces(&in, faces, normals, "normal index");
    } else if (token == "MeshTextureCoords") {
      const uint32_t n = in.Dword("a texture coordinate count");
      in.Expect(";", "after the texture coordinate count");
      Vectors(&in, n, 2, "texture coordinate", "texture coordinates",
              "the texture coordinate count");
    } else if (token == "SkinWeights") {
      in.String("a SkinWeights node name");
      const uint32_t n = in.Dword("a SkinWeights weight count");
      in.Expect(";", "after the weight count");
      const int64_t limit =
          !open.empty() && open.back().type == "Mesh" ? open.back().mesh_vertices : -1;
      const std::string range = limit < 0
                                    ? std::string("a skinned vertex index")
                                    : "a skinned vertex index in 0.." + std::to_string(limit - 1);
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t index = in.Dword(range, /*annotate=*/limit < 0);
        if (limit >= 0 && index >= limit) in.Fail(range, std::to_string(index));
        ArraySeparator(&in, i, n, "vertex index", "vertex indices", "the weight count");
      }
      for (uint32_t i = 0; i < n; ++i) {
        in.Float("a skin weight");
        ArraySeparator(&in, i, n, "weight", "weights", "the weight count");
      }
      Matrix(&in, "SkinWeights offset matrix");
    } else if (token == "FrameTransformMatrix") {
      Matrix(&in, "FrameTransformMatrix");
    } else if (token == "AnimationKey") {
      const uint32_t type = in.Dword("an AnimationKey key type");
      if (type > 4)
        in.Fail("a key type 0 (rotation), 1 (scale), 2 (position), 3 or 4 (matrix)",
                std::to_string(type));
      in.Expect(";", "after the key type");
      const uint32_t values = type == 0 ? 4 : type <= 2 ? 3 : 16;
      const uint32_t keys = in.Dword("an AnimationKey key count");
      in.Expect(";", "after the key count");
      for (uint32_t k = 0; k < keys; ++k) {
        in.Dword("a key time");
        in.Expect(";", "after the key time");
        const uint32_t n = in.Dword("a key value count");
        if (n != values)
          in.Fail(std::to_string(values) + " values per key for key type " + std::to_string(type),
                  std::to_string(n));
        in.Expect(";", "after the key value count");
        for (uint32_t i = 0; i < n; ++i) {
          in.Float("a key value");
          ArraySeparator(&in, i, n, "key value", "key values", "the key value count");
        }
        in.Expect(";", "after the key values");
        ArraySeparator(&in, k, keys, "key", "keys", "the key count");
      }
    } else if (token == "AnimTicksPerSecond") {
      if (in.Dword("AnimTicksPerSecond (ticks per second)") == 0)
        in.Fail("AnimTicksPerSecond of at least 1", "0");
      in.Expect(";", "after AnimTicksPerSecond");
    } else {
      open.push_back({token, line, -1});  // an object this check does not read: its braces only
      continue;
    }
    in.Expect("}", "closing the " + std::string(token) + " opened on line " + std::to_string(line));
  }
  if (!open.empty()) {
    const Open& last = open.back();
    in.Fail("'}' closing the " + std::string(last.type == "{" ? "'{'" : last.type) +
                " opened on line " + std::to_string(last.line),
            {});
  }
}

void CheckXFileBeforeImport(const std::string& path) {
  char header[kHeaderSize];
  std::ifstream in(path, std::ios::binary);
  if (!in.read(header, kHeaderSize)) return;  // too short for any .X file: assimp decides
  if (!IsTextXFile(std::string_view(header, kHeaderSize))) return;
  CheckXText(path, ReadFileToString(path));
}

}  // namespace deepcap
