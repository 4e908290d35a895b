#include "learn/learning_rate.h"

#include <cmath>

#include "core/error.h"

namespace deepcap {

void CheckLearningRateSchedule(const std::string& schedule) {
  if (schedule != "constant" && schedule != "cosine")
    throw Error("--lr_schedule: expected constant or cosine, found '" + schedule + "'");
}

double LearningRate(const std::string& schedule, double base, int iteration, int iterations) {
  CheckLearningRateSchedule(schedule);
  if (schedule == "constant" || iterations <= 1) return base;
  constexpr double kFloor = 0.01;
  const double progress = static_cast<double>(iteration) / (iterations - 1);
  return base * (kFloor + (1 - kFloor) * 0.5 * (1 + std::cos(M_PI * progress)));
}

}  // namespace deepcap
