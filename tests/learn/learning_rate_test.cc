#include "learn/learning_rate.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

TEST(LearningRate, ConstantStaysAtTheBase) {
  EXPECT_EQ(LearningRate("constant", 1e-3, 0, 10), 1e-3);
  EXPECT_EQ(LearningRate("constant", 1e-3, 9, 10), 1e-3);
}

TEST(LearningRate, CosineFallsFromTheBaseToOnePercent) {
  EXPECT_DOUBLE_EQ(LearningRate("cosine", 2.0, 0, 101), 2.0);
  EXPECT_DOUBLE_EQ(LearningRate("cosine", 2.0, 50, 101), 2.0 * (0.01 + 0.99 * 0.5));
  EXPECT_DOUBLE_EQ(LearningRate("cosine", 2.0, 100, 101), 0.02);
  EXPECT_LT(LearningRate("cosine", 2.0, 60, 101), LearningRate("cosine", 2.0, 59, 101));
}

TEST(LearningRate, UnknownSchedulesAreRefused) {
  EXPECT_THROW(CheckLearningRateSchedule("step"), Error);
  EXPECT_THROW(LearningRate("linear", 1.0, 0, 2), Error);
}

}  // namespace
}  // namespace deepcap
