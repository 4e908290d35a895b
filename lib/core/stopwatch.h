// Elapsed wall-clock time since a steady_clock time point, for the timings reports print.
#pragma once

#include <chrono>

namespace deepcap {

inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

inline double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return 1000.0 * SecondsSince(start);
}

}  // namespace deepcap
