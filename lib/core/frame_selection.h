// Frame selections as given on command lines: "" (all), "0,10,20" (a list) or "a:b[:step]"
// (the half-open range [a, b) every step frames; b may be omitted for "to the end"), and shards
// ("i/n") that split a selection over a cluster.
#pragma once

#include <string>
#include <vector>

namespace deepcap {

// Frame indices in [0, num_frames) selected by `spec`. Throws Error naming the flag text when the
// spec is malformed or selects a frame outside the range.
std::vector<int> ParseFrameSelection(const std::string& spec, int num_frames);

// Frame numbers (as file names and sequence.json use them) selected by `spec` among `available`
// (sorted or not; the result keeps its order): "" all; "a:b[:step]" those n with a <= n < b and
// (n - a) % step == 0 (b omitted: no upper bound); "n,m,..." those listed, each of which must be
// available; a list may mix numbers and ranges ("0:100,200:300,450"), each range selecting some
// frame. Throws Error naming `flag`, the spec and the available range ("800..999, 200
// frames") when nothing is selected or a listed number is missing.
std::vector<int> SelectFrameNumbers(const std::string& spec, const std::vector<int>& available,
                                    const std::string& flag = "--frames");
// The same selection as positions in `available` (for files that list frames in order, such as
// a prediction's meshes.meshes): SelectFramePositions("801:803", {800, 801, 802}) is {1, 2}.
std::vector<int> SelectFramePositions(const std::string& spec, const std::vector<int>& available,
                                      const std::string& flag = "--frames");

// A cluster array job's share of a frame list: the index-th (0-based) of count contiguous chunks.
struct Shard {
  int index = 0;
  int count = 1;
};

// "i/n" with 0 <= i < n; "" is the whole list (0/1). Throws Error "--shard: expected i/n with
// 0 <= i < n, found '<spec>'" (it names the flag whose syntax this is).
Shard ParseShard(const std::string& spec);
// Chunk i of n takes frames [size * i / n, size * (i + 1) / n): sizes differ by at most one, the
// later chunks are the larger, and the chunks of 0/n ... n-1/n join to `frames`.
std::vector<int> ShardFrames(const std::vector<int>& frames, const Shard& shard);

}  // namespace deepcap
