#include "core/string_list.h"

namespace deepcap {

std::vector<std::string> SplitList(std::string_view text, char separator, bool keep_empty) {
  std::vector<std::string> items;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(separator, start);
    std::string_view item = text.substr(start, end == std::string_view::npos ? end : end - start);
    const size_t first = item.find_first_not_of(" \t");
    item = first == std::string_view::npos
               ? std::string_view()
               : item.substr(first, item.find_last_not_of(" \t") - first + 1);
    if (keep_empty || !item.empty()) items.emplace_back(item);
    if (end == std::string_view::npos) return items;
    start = end + 1;
  }
}

}  // namespace deepcap
