#include "core/frame_selection.h"

#include "core/error.h"
#include "core/text_file.h"

namespace deepcap {
namespace {

std::vector<std::string> Split(const std::string& s, char separator) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t end = s.find(separator, start);
    parts.push_back(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

int ParseIndex(const std::string& spec, const std::string& token) {
  int value;
  if (!ParseInt(token, &value) || value < 0)
    throw Error("frames '" + spec + "': expected a non-negative integer, found '" + token + "'");
  return value;
}

}  // namespace

std::vector<int> ParseFrameSelection(const std::string& spec, int num_frames) {
  std::vector<int> frames;
  if (spec.empty()) {
    for (int f = 0; f < num_frames; ++f) frames.push_back(f);
    return frames;
  }
  if (spec.find(':') != std::string::npos) {
    const std::vector<std::string> parts = Split(spec, ':');
    if (parts.size() > 3) throw Error("frames '" + spec + "': expected a:b[:step]");
    const int begin = parts[0].empty() ? 0 : ParseIndex(spec, parts[0]);
    const int end = parts[1].empty() ? num_frames : ParseIndex(spec, parts[1]);
    const int step = parts.size() == 3 ? ParseIndex(spec, parts[2]) : 1;
    if (step <= 0) throw Error("frames '" + spec + "': expected a positive step");
    if (end > num_frames || begin >= end)
      throw Error("frames '" + spec + "': expected a range inside [0, " +
                  std::to_string(num_frames) + ")");
    for (int f = begin; f < end; f += step) frames.push_back(f);
    return frames;
  }
  for (const std::string& part : Split(spec, ',')) {
    const int f = ParseIndex(spec, part);
    if (f >= num_frames)
      throw Error("frames '" + spec + "': frame " + part + " is outside [0, " +
                  std::to_string(num_frames) + ")");
    frames.push_back(f);
  }
  return frames;
}

}  // namespace deepcap
