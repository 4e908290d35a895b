#include "synth/pose_augmentation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

// A root translation and rotation (the root chain), then a branch: a limited DOF, a free one,
// and one the motion never moves.
Skeleton BranchingSkeleton() {
  Skeleton s;
  auto joint = [&](const char* name, int parent, JointType type) {
    Joint j;
    j.name = name;
    j.parent = parent;
    j.type = type;
    s.joints.push_back(j);
  };
  joint("root_t", -1, JointType::kPrismatic);
  joint("root_r", 0, JointType::kRevolute);
  joint("left", 1, JointType::kRevolute);
  joint("right", 1, JointType::kRevolute);
  joint("head", 1, JointType::kRevolute);
  const char* names[] = {"tx", "ry", "left", "right", "head"};
  for (int d = 0; d < 5; ++d) {
    Dof dof;
    dof.name = names[d];
    dof.joints = {{d, 1.0}};
    s.dofs.push_back(dof);
  }
  s.dofs[2].has_limits = true;
  s.dofs[2].lower = -0.5;
  s.dofs[2].upper = 0.5;
  s.Finalize();
  return s;
}

Motion RandomWalk(int frames, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0.0, 0.03);
  Motion m;
  m.fps = 25;
  Eigen::VectorXd pose = Eigen::VectorXd::Zero(5);
  pose[4] = 0.2;  // never moves
  for (int i = 0; i < frames; ++i) {
    for (int d = 0; d < 4; ++d) pose[d] += step(rng);
    pose[2] = std::clamp(pose[2], -0.5, 0.5);
    m.frames.push_back(pose);
    m.frame_ids.push_back(i);
  }
  return m;
}

std::vector<int> Range(int begin, int end) {
  std::vector<int> v;
  for (int i = begin; i < end; ++i) v.push_back(i);
  return v;
}

TEST(PoseAugmentation, NoCopiesLeavesTheMotionAlone) {
  const Skeleton s = BranchingSkeleton();
  Motion m = RandomWalk(50, 1);
  const Motion original = m;
  const std::vector<int> frames = {3, 7, 9};
  EXPECT_EQ(AugmentPoses(s, PoseAugmentationOptions(), frames, &m), frames);
  ASSERT_EQ(m.NumFrames(), 50);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(m.frames[i], original.frames[i]);
}

TEST(PoseAugmentation, CopiesOffsetTheBodyDofsSmoothlyWithinLimits) {
  const Skeleton s = BranchingSkeleton();
  const int n = 2000;
  Motion m = RandomWalk(n, 2);
  const Motion original = m;
  const std::vector<int> frames = Range(0, 1500);  // the deviation comes from these alone
  PoseAugmentationOptions options;
  options.copies = 2;
  options.amplitude = 0.75;
  const std::vector<int> selected = AugmentPoses(s, options, frames, &m);
  ASSERT_EQ(m.NumFrames(), 3 * n);
  ASSERT_EQ(selected.size(), 3 * frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(selected[k], frames[k]);
    EXPECT_EQ(selected[frames.size() + k], n + frames[k]);
    EXPECT_EQ(selected[2 * frames.size() + k], 2 * n + frames[k]);
  }
  for (int i = 0; i < n; ++i) EXPECT_EQ(m.frames[i], original.frames[i]);

  double mean = 0, square = 0;
  for (int f : frames) {
    mean += original.frames[f][3];
    square += original.frames[f][3] * original.frames[f][3];
  }
  mean /= frames.size();
  const double deviation = std::sqrt(square / frames.size() - mean * mean);
  // The steepest the offset can change between frames: three sines at the highest frequency.
  const double max_step = options.amplitude * deviation * std::sqrt(2.0 / 3.0) * 3 * 2 * M_PI *
                          options.max_frequency_hz / m.fps;
  for (int c = 1; c <= 2; ++c) {
    double offset_square = 0, previous = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd& pose = m.frames[c * n + i];
      EXPECT_EQ(m.frame_ids[c * n + i], c * n + i);
      EXPECT_EQ(pose[0], original.frames[i][0]);  // root chain kept
      EXPECT_EQ(pose[1], original.frames[i][1]);
      EXPECT_EQ(pose[4], original.frames[i][4]);  // a DOF the motion never moves
      EXPECT_GE(pose[2], -0.5);
      EXPECT_LE(pose[2], 0.5);
      const double offset = pose[3] - original.frames[i][3];
      if (i > 0) EXPECT_LE(std::abs(offset - previous), max_step * 1.0001) << i;
      previous = offset;
      offset_square += offset * offset;
    }
    // Unit-RMS sines: the offset's RMS is about amplitude standard deviations.
    const double rms = std::sqrt(offset_square / n);
    EXPECT_GT(rms, 0.5 * options.amplitude * deviation) << c;
    EXPECT_LT(rms, 1.5 * options.amplitude * deviation) << c;
  }
  // The copies differ from each other.
  EXPECT_GT((m.frames[n + 100] - m.frames[2 * n + 100]).norm(), 1e-3);
}

TEST(PoseAugmentation, SeededAndDeterministic) {
  const Skeleton s = BranchingSkeleton();
  PoseAugmentationOptions options;
  options.copies = 1;
  Motion a = RandomWalk(100, 3), b = a, c = a;
  AugmentPoses(s, options, Range(0, 100), &a);
  AugmentPoses(s, options, Range(0, 100), &b);
  options.seed = 2;
  AugmentPoses(s, options, Range(0, 100), &c);
  EXPECT_EQ(a.frames[150], b.frames[150]);
  EXPECT_NE(a.frames[150], c.frames[150]);
}

std::string ErrorOf(const PoseAugmentationOptions& options, Motion m) {
  try {
    AugmentPoses(BranchingSkeleton(), options, {0, 1}, &m);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(PoseAugmentation, BadOptionsAreErrors) {
  PoseAugmentationOptions o;
  o.copies = -1;
  EXPECT_THAT(ErrorOf(o, RandomWalk(5, 1)), HasSubstr("copies >= 0"));
  o.copies = 1;
  o.amplitude = -1;
  EXPECT_THAT(ErrorOf(o, RandomWalk(5, 1)), HasSubstr("amplitude >= 0"));
  o.amplitude = 1;
  o.max_frequency_hz = 0.01;
  EXPECT_THAT(ErrorOf(o, RandomWalk(5, 1)), HasSubstr("min_frequency_hz <= max_frequency_hz"));
  o.max_frequency_hz = 1;
  Motion no_rate = RandomWalk(5, 1);
  no_rate.fps = 0;
  EXPECT_THAT(ErrorOf(o, no_rate), HasSubstr("positive frame rate"));
  Motion wrong = RandomWalk(5, 1);
  for (Eigen::VectorXd& f : wrong.frames) f.conservativeResize(3);
  EXPECT_THAT(ErrorOf(o, wrong), HasSubstr("the motion has 3 DOFs, the skeleton 5"));
}

}  // namespace
}  // namespace deepcap
