// Lists given as one string, as command-line flags take them ("cam00,cam03", "OUT_0,OUT_1").
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace deepcap {

// The items of `text` between `separator`s, each without surrounding spaces and tabs. Empty items
// are dropped ("a,,b" and " a , b ," give {"a", "b"}; "" gives {}) unless `keep_empty`, for
// syntaxes where a position matters ("5:" in a frame range: {"5", ""}; "" gives {""}).
std::vector<std::string> SplitList(std::string_view text, char separator = ',',
                                   bool keep_empty = false);

}  // namespace deepcap
