// A strict reader of the YAML subset that OpenCV's cv::FileStorage writes and EasyMocap's
// intri.yml / extri.yml use, so that camera files are read without OpenCV's YAML parser (OpenCV
// 4.6's parser hangs on some malformed inputs). The subset:
//
//   %YAML:1.0                      first line (also "%YAML 1.x")
//   ---                            optional, once, before the first key
//   # comment                      whole-line, or after a space at the end of a line (not after
//                                  an unquoted word: OpenCV reads it as part of the word)
//   key: 1080                      scalars: a plain word or number, "double" or 'single' quoted
//   names:                         a block list of scalars, the items equally indented (> 0)
//     - "01"
//   names: [ "01", cam_b ]         a flow list of scalars; it may go on on lines indented
//                                  at least 2 more than its key
//   K_01: !!opencv-matrix          rows, cols (integers), dt (u c w s i f d h, optionally with a
//     rows: 3                      channel count: "3u") and data, a flow list of
//     cols: 3                      rows x cols x channels finite numbers; any order, each once,
//     dt: d                        equally indented
//     data: [ 1., 0., 640.,
//        0., 1., 360., 0., 0., 1. ]
//
// Keys are top-level only, of letters, digits, '_' and '-' (starting with a letter or '_'), each
// once. Anything else is refused with an Error "FILE:LINE: expected ...": other bytes than
// printable ASCII, spaces and line ends (LF or CRLF), tabs, nested lists or mappings, flow
// mappings, anchors, other tags, multi-line strings, NaN and infinity, and plain scalars that
// start like a number (a digit, '+', '-', '.') but are no number both readers read alike ("1a",
// "010" octal and "0x10" hex to OpenCV, integers beyond int32), and plain words starting with '-'
// (a list to OpenCV). What is accepted reads the same through cv::FileStorage (differential
// fuzzing). Time and memory are linear in the input (no recursion), which is at most
// kMaxOpenCvYamlBytes, and a list or matrix holds at most kMaxOpenCvYamlValues values.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace deepcap {

constexpr size_t kMaxOpenCvYamlBytes = size_t{16} << 20;  // camera files are a few KB
constexpr int kMaxOpenCvYamlValues = 1 << 20;
constexpr int kMaxOpenCvYamlKeys = 1 << 16;

struct OpenCvYamlScalar {
  std::string text;     // unquoted and unescaped
  bool quoted = false;  // written in quotes: a string even when it reads as a number ("01")
  int line = 0;
};

struct OpenCvYamlMatrix {
  int rows = 0;
  int cols = 0;
  int channels = 1;
  char depth = 'd';          // OpenCV's type letter: u c w s i f d h
  std::vector<double> data;  // rows x cols x channels values, row-major, channels interleaved
  int data_line = 0;         // of the 'data:' line
};

struct OpenCvYamlValue {
  enum class Kind { kScalar, kList, kMatrix };
  Kind kind = Kind::kScalar;
  int line = 0;                        // of its key
  OpenCvYamlScalar scalar;             // kScalar
  std::vector<OpenCvYamlScalar> list;  // kList (possibly empty)
  OpenCvYamlMatrix matrix;             // kMatrix
};

// What the kind of a value is called in error messages ("a scalar", "a list", "an
// opencv-matrix").
const char* DescribeKind(OpenCvYamlValue::Kind kind);

struct OpenCvYamlFile {
  std::string name;  // the path, for error messages
  std::map<std::string, OpenCvYamlValue> values;

  // The value under a top-level key, or nullptr when the file has none.
  const OpenCvYamlValue* Find(const std::string& key) const;
  // A plain (unquoted) scalar as a finite number; otherwise throws
  // "NAME:LINE: expected WHAT (a finite number), found 'TEXT'".
  double Number(const OpenCvYamlScalar& scalar, const std::string& what) const;
  // Throws Error "NAME:LINE: expected EXPECTED[, found 'FOUND']".
  [[noreturn]] void Fail(int line, const std::string& expected,
                         const std::string& found = "") const;
};

// Parses `text`; `name` is used in error messages.
OpenCvYamlFile ParseOpenCvYaml(const std::string& name, std::string_view text);
// Reads and parses `path`; files larger than kMaxOpenCvYamlBytes are refused before reading.
OpenCvYamlFile ReadOpenCvYaml(const std::string& path);

}  // namespace deepcap
