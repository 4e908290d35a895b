#include "core/temporal_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"

namespace deepcap {
namespace {

using Trajectories = std::vector<std::vector<Eigen::Vector3d>>;

// One point moving as position(frame).
template <typename F>
Trajectories OnePoint(const std::vector<int>& ids, F position) {
  Trajectories t;
  for (int id : ids) t.push_back({position(id)});
  return t;
}

std::vector<int> Range(int begin, int end, int step = 1) {
  std::vector<int> ids;
  for (int i = begin; i < end; i += step) ids.push_back(i);
  return ids;
}

TEST(TemporalFilter, GaussianKeepsLinearMotionAndComputesTheWeightsByHand) {
  const std::vector<int> ids = Range(0, 12);
  const auto linear = [](int f) { return Eigen::Vector3d(3.0 * f, -2.0 * f + 1, 7.0); };
  TemporalFilterOptions o;  // Gaussian over 5, offline
  const Trajectories out = FilterTrajectories(ids, OnePoint(ids, linear), o);
  for (size_t i = 0; i < ids.size(); ++i)
    EXPECT_NEAR((out[i][0] - linear(ids[i])).norm(), 0.0, 1e-12) << i;
  // A single spike of 1 at frame 6: sigma = 1, weights exp(-k^2/2) over k = -2..2.
  const Trajectories spike = FilterTrajectories(
      ids, OnePoint(ids, [](int f) { return Eigen::Vector3d(f == 6, 0, 0); }), o);
  const double total = 1 + 2 * std::exp(-0.5) + 2 * std::exp(-2.0);
  EXPECT_NEAR(spike[6][0].x(), 1 / total, 1e-12);
  EXPECT_NEAR(spike[5][0].x(), std::exp(-0.5) / total, 1e-12);
  EXPECT_NEAR(spike[8][0].x(), std::exp(-2.0) / total, 1e-12);
  EXPECT_EQ(spike[9][0].x(), 0.0);
  // Frame 1 has one neighbour on each side: the window shrinks to 3.
  const Trajectories early = FilterTrajectories(
      ids, OnePoint(ids, [](int f) { return Eigen::Vector3d(f == 0, 0, 0); }), o);
  EXPECT_EQ(early[0][0].x(), 1.0);  // a run's ends stay as they are
  EXPECT_NEAR(early[1][0].x(), std::exp(-0.5) / (1 + 2 * std::exp(-0.5)), 1e-12);
}

TEST(TemporalFilter, GaussianReducesNoiseAndTheOnlineModeUsesOnlyThePast) {
  const std::vector<int> ids = Range(0, 400);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 10.0);
  const Trajectories noisy =
      OnePoint(ids, [&](int) { return Eigen::Vector3d(noise(rng), noise(rng), noise(rng)); });
  TemporalFilterOptions o;
  auto variance = [](const Trajectories& t) {
    double s = 0;
    for (const auto& f : t) s += f[0].squaredNorm() / 3;
    return s / t.size();
  };
  // White noise through normalised weights w: variance times sum w^2.
  const double w[] = {std::exp(-2.0), std::exp(-0.5), 1.0, std::exp(-0.5), std::exp(-2.0)};
  double total = 0, squares = 0;
  for (double x : w) total += x, squares += x * x;
  const double ratio = variance(FilterTrajectories(ids, noisy, o)) / variance(noisy);
  EXPECT_NEAR(ratio, squares / (total * total), 0.03);
  // Online: a change at frame 100 shows nowhere before it.
  o.online = true;
  Trajectories step = OnePoint(ids, [](int f) { return Eigen::Vector3d(f >= 100 ? 50 : 0, 0, 0); });
  const Trajectories causal = FilterTrajectories(ids, step, o);
  EXPECT_EQ(causal[99][0].x(), 0.0);
  EXPECT_GT(causal[100][0].x(), 0.0);
  EXPECT_LT(causal[100][0].x(), 50.0);
  EXPECT_NEAR(causal[104][0].x(), 50.0, 1e-12);  // the window (5) has passed the step
  o.online = false;
  EXPECT_GT(FilterTrajectories(ids, step, o)[99][0].x(), 0.0);  // offline looks ahead
}

TEST(TemporalFilter, GapsSplitRunsAndBadInputIsRefused) {
  // Every 20th frame with frame 60 missing: 0,20,40 | 80,100,120. A spike at 40 stays in its run.
  const std::vector<int> ids = {0, 20, 40, 80, 100, 120};
  const Trajectories t =
      OnePoint(ids, [](int f) { return Eigen::Vector3d(f == 40 ? 9 : 0, 0, 0); });
  TemporalFilterOptions o;
  o.window = 3;
  const Trajectories out = FilterTrajectories(ids, t, o);
  EXPECT_GT(out[1][0].x(), 0.0);
  EXPECT_EQ(out[2][0].x(), 9.0);  // the end of its run
  EXPECT_EQ(out[3][0].x(), 0.0);  // across the gap: untouched
  o.window = 4;
  EXPECT_THROW(FilterTrajectories(ids, t, o), Error);
  o.window = 3;
  EXPECT_THROW(FilterTrajectories({0, 20, 20, 80, 100, 120}, t, o), Error);
  EXPECT_THROW(FilterTrajectories({0, 1}, t, o), Error);
  EXPECT_THROW(ParseSmoothingFilter("kalman"), Error);
  EXPECT_EQ(ParseSmoothingFilter("one_euro"), SmoothingFilter::kOneEuro);
}

TEST(TemporalFilter, OneEuroFollowsItsRecurrenceAndSmoothsLessWhenFast) {
  const std::vector<int> ids = Range(0, 3);
  TemporalFilterOptions o;
  o.filter = SmoothingFilter::kOneEuro;
  o.fps = 10;
  o.min_cutoff_hz = 1.0;
  o.beta = 0.0;
  o.derivative_cutoff_hz = 1.0;
  // x = 0, 10, 10 at dt = 0.1 s, beta 0: a = 1 / (1 + tau / dt), tau = 1 / (2 pi).
  const Trajectories in = {
      {Eigen::Vector3d(0, 0, 0)}, {Eigen::Vector3d(10, 0, 0)}, {Eigen::Vector3d(10, 0, 0)}};
  const Trajectories out = FilterTrajectories(ids, in, o);
  const double a = 1 / (1 + 1 / (2 * M_PI) / 0.1);
  EXPECT_EQ(out[0][0].x(), 0.0);
  EXPECT_NEAR(out[1][0].x(), 10 * a, 1e-12);
  EXPECT_NEAR(out[2][0].x(), a * 10 + (1 - a) * 10 * a, 1e-12);
  // With beta > 0 a fast move is followed more closely than with beta = 0.
  const std::vector<int> many = Range(0, 50);
  const Trajectories ramp = OnePoint(many, [](int f) { return Eigen::Vector3d(100.0 * f, 0, 0); });
  o.fps = 25;
  const double lag_slow = ramp[49][0].x() - FilterTrajectories(many, ramp, o)[49][0].x();
  o.beta = 0.01;
  const double lag_fast = ramp[49][0].x() - FilterTrajectories(many, ramp, o)[49][0].x();
  EXPECT_GT(lag_slow, 0.0);
  EXPECT_LT(lag_fast, 0.5 * lag_slow);
  // A constant stays constant.
  const Trajectories still = OnePoint(many, [](int) { return Eigen::Vector3d(1, 2, 3); });
  for (const auto& f : FilterTrajectories(many, still, o))
    EXPECT_EQ(f[0], Eigen::Vector3d(1, 2, 3));
}

}  // namespace
}  // namespace deepcap
