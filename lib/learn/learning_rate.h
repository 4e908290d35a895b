// Learning-rate schedules for training: "constant", or "cosine" (from the base rate down to 1 % of
// it over the run). The cosine decay settles the last iterate: on the DDC recipe a constant rate
// left the final PoseNet's root rotation noisy (3DPCK 91.5 % against 95.1 % at a checkpoint
// halfway).
#pragma once

#include <string>

namespace deepcap {

// Error unless `schedule` is one of the names above.
void CheckLearningRateSchedule(const std::string& schedule);

// The rate at 0-based `iteration` of `iterations`.
double LearningRate(const std::string& schedule, double base, int iteration, int iterations);

}  // namespace deepcap
