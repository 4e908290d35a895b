#include "core/frame_selection.h"

#include <algorithm>

#include "core/error.h"
#include "core/string_list.h"
#include "core/text_file.h"

namespace deepcap {
namespace {

int ParseIndex(const std::string& spec, const std::string& token) {
  int value;
  if (!ParseInt(token, &value) || value < 0)
    throw Error("frames '" + spec + "': expected a non-negative integer, found '" + token + "'");
  return value;
}

std::string DescribeNumbers(const std::vector<int>& numbers) {
  if (numbers.empty()) return "none";
  const auto [lo, hi] = std::minmax_element(numbers.begin(), numbers.end());
  return std::to_string(*lo) + ".." + std::to_string(*hi) + ", " + std::to_string(numbers.size()) +
         " frames";
}

}  // namespace

std::vector<int> SelectFrameNumbers(const std::string& spec, const std::vector<int>& available,
                                    const std::string& flag) {
  if (spec.empty()) return available;
  const auto fail = [&](const std::string& what) -> void {
    throw Error(flag + " '" + spec + "': " + what + " (the frame numbers are " +
                DescribeNumbers(available) + ")");
  };
  std::vector<int> selected;
  // Each comma-separated item is a frame number or a range; a range keeps `available`'s order.
  for (const std::string& item : SplitList(spec, ',', /*keep_empty=*/true)) {
    if (item.find(':') == std::string::npos) {
      const int n = ParseIndex(spec, item);
      if (std::find(available.begin(), available.end(), n) == available.end())
        fail("frame " + item + " is not in the sequence");
      selected.push_back(n);
      continue;
    }
    const std::vector<std::string> parts = SplitList(item, ':', /*keep_empty=*/true);
    if (parts.size() > 3) fail("expected a:b[:step]");
    const int begin = parts[0].empty() ? 0 : ParseIndex(spec, parts[0]);
    const bool open_end = parts[1].empty();
    const int end = open_end ? 0 : ParseIndex(spec, parts[1]);
    const int step = parts.size() == 3 ? ParseIndex(spec, parts[2]) : 1;
    if (step <= 0) fail("expected a positive step");
    if (!open_end && begin >= end) fail("expected a < b");
    const size_t before = selected.size();
    for (int n : available) {
      if (n >= begin && (open_end || n < end) && (n - begin) % step == 0) selected.push_back(n);
    }
    if (selected.size() == before)
      fail(item == spec ? "selects no frame" : item + " selects no frame");
  }
  return selected;
}

std::vector<int> SelectFramePositions(const std::string& spec, const std::vector<int>& available,
                                      const std::string& flag) {
  std::vector<int> positions;
  for (int n : SelectFrameNumbers(spec, available, flag))
    positions.push_back(
        static_cast<int>(std::find(available.begin(), available.end(), n) - available.begin()));
  return positions;
}

std::vector<int> ParseFrameSelection(const std::string& spec, int num_frames) {
  std::vector<int> frames;
  if (spec.empty()) {
    for (int f = 0; f < num_frames; ++f) frames.push_back(f);
    return frames;
  }
  if (spec.find(':') != std::string::npos) {
    const std::vector<std::string> parts = SplitList(spec, ':', /*keep_empty=*/true);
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
  for (const std::string& part : SplitList(spec, ',', /*keep_empty=*/true)) {
    const int f = ParseIndex(spec, part);
    if (f >= num_frames)
      throw Error("frames '" + spec + "': frame " + part + " is outside [0, " +
                  std::to_string(num_frames) + ")");
    frames.push_back(f);
  }
  return frames;
}

Shard ParseShard(const std::string& spec) {
  Shard shard;
  if (spec.empty()) return shard;
  const std::vector<std::string> parts = SplitList(spec, '/', /*keep_empty=*/true);
  if (parts.size() != 2 || !ParseInt(parts[0], &shard.index) || !ParseInt(parts[1], &shard.count) ||
      shard.count <= 0 || shard.index < 0 || shard.index >= shard.count)
    throw Error("--shard: expected i/n with 0 <= i < n, found '" + spec + "'");
  return shard;
}

std::vector<int> ShardFrames(const std::vector<int>& frames, const Shard& shard) {
  const size_t begin = frames.size() * shard.index / shard.count;
  const size_t end = frames.size() * (shard.index + 1) / shard.count;
  return std::vector<int>(frames.begin() + begin, frames.begin() + end);
}

}  // namespace deepcap
