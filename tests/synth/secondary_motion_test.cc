#include "synth/secondary_motion.h"

#include <gtest/gtest.h>

namespace deepcap {
namespace {

// Two unconnected nodes, one loose (rigidity 10) and one stiff (200), carried along x with a
// sudden stop: the loose one overshoots more and both settle back.
EmbeddedGraph TwoNodes() {
  EmbeddedGraph graph;
  graph.node_vertex = {0, 1};
  graph.node_position = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 100, 0)};
  graph.node_radius = {3, 3};
  graph.node_rigidity = {10.0, 200.0};
  graph.RebuildAdjacency();
  return graph;
}

std::vector<std::vector<double>> Simulate(const SecondaryMotionOptions& options) {
  const EmbeddedGraph graph = TwoNodes();
  SecondaryMotion simulation(graph, options, 50.0);
  std::vector<std::vector<double>> out;
  std::vector<RigidTransformd> skinning(2);
  for (int f = 0; f < 150; ++f) {
    const double x = f < 50 ? 0.0 : (f < 60 ? 20.0 * (f - 50) : 200.0);  // move, then stop
    std::vector<Eigen::Vector3d> nodes = {Eigen::Vector3d(x, 0, 0), Eigen::Vector3d(x, 100, 0)};
    std::vector<double> t;
    simulation.Step(nodes, skinning, &t);
    out.push_back(t);
  }
  return out;
}

TEST(SecondaryMotion, LooseNodesSwingMoreThanStiffOnesAndSettle) {
  SecondaryMotionOptions options;
  options.smoothing_passes = 0;
  const auto t = Simulate(options);
  double loose = 0, stiff = 0;
  for (const auto& frame : t) {
    loose = std::max(loose, std::abs(frame[0]));
    stiff = std::max(stiff, std::abs(frame[3]));
  }
  EXPECT_GT(loose, 5.0);                  // mm of lag when the motion starts and stops
  EXPECT_LT(stiff, loose / 5);            // skin barely moves
  EXPECT_LT(std::abs(t.back()[0]), 0.5);  // settled
  EXPECT_EQ(t[10][0], 0.0);               // no motion, no offset
}

TEST(SecondaryMotion, DeterministicForASeedAndOffWithZeroStrength) {
  SecondaryMotionOptions options;
  options.seed = 5;
  EXPECT_EQ(Simulate(options), Simulate(options));
  SecondaryMotionOptions other = options;
  other.seed = 6;  // another seed jitters the frequencies
  EXPECT_NE(Simulate(options), Simulate(other));
  options.strength = 0.0;
  for (const auto& frame : Simulate(options))
    for (double v : frame) EXPECT_EQ(v, 0.0);
}

TEST(SecondaryMotion, OffsetsAreClampedAndInTheNodesCanonicalFrame) {
  SecondaryMotionOptions options;
  options.max_offset_mm = 2.0;
  options.smoothing_passes = 0;
  const EmbeddedGraph graph = TwoNodes();
  SecondaryMotion simulation(graph, options, 50.0);
  // The nodes' skinning turns x into y: the canonical offset is the world lag turned back.
  std::vector<RigidTransformd> skinning(
      2, RigidTransformd(RotationZ(M_PI / 2), Eigen::Vector3d::Zero()));
  std::vector<double> t;
  for (int f = 0; f < 3; ++f) {
    const double x = 30.0 * f * f;
    simulation.Step({Eigen::Vector3d(x, 0, 0), Eigen::Vector3d(x, 100, 0)}, skinning, &t);
  }
  const Eigen::Vector3d canonical(t[0], t[1], t[2]);
  EXPECT_NEAR(canonical.norm(), 2.0, 1e-9);
  // World lag is along -x; R^T (-x) = +y for a 90 degree turn about z.
  EXPECT_GT(canonical.y(), 1.9);
}

}  // namespace
}  // namespace deepcap
