#include "core/progress_meter.h"

#include <gtest/gtest.h>

#include <sstream>

namespace deepcap {
namespace {

TEST(ProgressMeter, LineHasRateAndEta) {
  const ProgressMeter meter(nullptr, "import", 100, "frames");
  EXPECT_EQ(meter.Line(25, 5.0), "import: 25/100 frames, 5.0 frames/s, ETA 15 s");
  EXPECT_EQ(meter.Line(100, 20.0), "import: 100/100 frames in 20.0 s (5.0 frames/s)");
}

TEST(ProgressMeter, ReportsAtMostOncePerIntervalAndAlwaysTheLast) {
  std::ostringstream out;
  ProgressMeter meter(&out, "x", 3, "items", /*interval_seconds=*/3600);
  meter.Update(1);
  meter.Update(2);
  EXPECT_EQ(out.str(), "");  // inside the interval
  meter.Update(3);
  EXPECT_NE(out.str().find("x: 3/3 items in "), std::string::npos) << out.str();
}

TEST(ProgressMeter, FinishReplacesAnEstimatedTotal) {
  std::ostringstream out;
  ProgressMeter meter(&out, "video", 100, "frames", /*interval_seconds=*/3600);
  meter.Update(50);
  meter.Finish(98);
  EXPECT_NE(out.str().find("video: 98/98 frames in "), std::string::npos) << out.str();
}

}  // namespace
}  // namespace deepcap
