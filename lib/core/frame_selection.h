// Frame selections as given on command lines: "" (all), "0,10,20" (a list) or "a:b[:step]"
// (the half-open range [a, b) every step frames; b may be omitted for "to the end").
#pragma once

#include <string>
#include <vector>

namespace deepcap {

// Frame indices in [0, num_frames) selected by `spec`. Throws Error naming the flag text when the
// spec is malformed or selects a frame outside the range.
std::vector<int> ParseFrameSelection(const std::string& spec, int num_frames);

}  // namespace deepcap
