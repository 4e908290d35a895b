// One-line progress reports for long loops: "LABEL: done/total UNIT, RATE UNIT/s, ETA S s", at
// most once per `interval_seconds` and always for the last item.
#pragma once

#include <chrono>
#include <ostream>
#include <string>

namespace deepcap {

class ProgressMeter final {
 public:
  // `out` may be null (silent). `total` > 0 items of `unit` (e.g. "frames").
  ProgressMeter(std::ostream* out, std::string label, long total, std::string unit,
                double interval_seconds = 1.0);

  // Reports that `done` items are finished (monotonic; done == total prints the final line).
  void Update(long done);

  // Prints the final line for `done` items (the total when it was only an estimate, as a video's
  // frame count).
  void Finish(long done);

  // The line Update would print for `done` items after `elapsed_seconds`.
  std::string Line(long done, double elapsed_seconds) const;

 private:
  std::ostream* out_;
  std::string label_, unit_;
  long total_;
  double interval_seconds_;
  std::chrono::steady_clock::time_point start_, last_report_;
};

}  // namespace deepcap
