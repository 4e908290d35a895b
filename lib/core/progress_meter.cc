#include "core/progress_meter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/stopwatch.h"

namespace deepcap {

ProgressMeter::ProgressMeter(std::ostream* out, std::string label, long total, std::string unit,
                             double interval_seconds)
    : out_(out),
      label_(std::move(label)),
      unit_(std::move(unit)),
      total_(std::max(total, 1L)),
      interval_seconds_(interval_seconds),
      start_(std::chrono::steady_clock::now()),
      last_report_(start_) {}

std::string ProgressMeter::Line(long done, double elapsed_seconds) const {
  const double rate = elapsed_seconds > 0 ? done / elapsed_seconds : 0.0;
  char text[160];
  if (done >= total_) {
    std::snprintf(text, sizeof(text), ": %ld/%ld %s in %.1f s (%.1f %s/s)", done, total_,
                  unit_.c_str(), elapsed_seconds, rate, unit_.c_str());
  } else {
    const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
    std::snprintf(text, sizeof(text), ": %ld/%ld %s, %.1f %s/s, ETA %.0f s", done, total_,
                  unit_.c_str(), rate, unit_.c_str(), std::ceil(eta));
  }
  return label_ + text;
}

void ProgressMeter::Update(long done) {
  if (out_ == nullptr) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ &&
      std::chrono::duration<double>(now - last_report_).count() < interval_seconds_)
    return;
  last_report_ = now;
  *out_ << Line(done, SecondsSince(start_)) << '\n' << std::flush;
}

}  // namespace deepcap

namespace deepcap {

void ProgressMeter::Finish(long done) {
  total_ = std::max(done, 1L);
  last_report_ = {};
  Update(total_);
}

}  // namespace deepcap
