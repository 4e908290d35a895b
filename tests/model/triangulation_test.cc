// Triangulation of multi-view detections: exact for exact projections through distortion, the
// confidences as weights, unconfident cameras ignored, and refusals.
#include "model/triangulation.h"

#include <gtest/gtest.h>

#include <random>

#include "synthetic_rig.h"

namespace deepcap {
namespace {

std::vector<Eigen::Vector3d> Detections(const Rig& rig, const Eigen::Vector3d& point) {
  std::vector<Eigen::Vector3d> d;
  for (const Camera& camera : rig.cameras) {
    const Eigen::Vector2d pixel = camera.Project(point);
    d.emplace_back(pixel.x(), pixel.y(), 0.9);
  }
  return d;
}

TEST(Triangulation, RecoversAPointFromItsProjections) {
  const Rig rig = testing::MakeRingRig({0, 900, 0}, 6);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-500, 500);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector3d point(u(rng), 900 + u(rng), u(rng));
    Eigen::Vector3d got;
    ASSERT_TRUE(TriangulateDetections(rig, Detections(rig, point), 0.1, &got));
    EXPECT_LT((got - point).norm(), 1e-6);
  }
}

TEST(Triangulation, IgnoresUnconfidentCamerasAndWeighsTheOthers) {
  const Rig rig = testing::MakeRingRig({0, 900, 0}, 4);
  const Eigen::Vector3d point(100, 1000, -50);
  std::vector<Eigen::Vector3d> d = Detections(rig, point);
  d[0].head<2>() += Eigen::Vector2d(300, -200);  // a wrong detection, unconfident
  d[0].z() = 0.05;
  Eigen::Vector3d got;
  ASSERT_TRUE(TriangulateDetections(rig, d, 0.1, &got));
  EXPECT_LT((got - point).norm(), 1e-6);
  // Confident, it pulls the point; less confident, less.
  d[0].z() = 0.9;
  ASSERT_TRUE(TriangulateDetections(rig, d, 0.1, &got));
  const double pulled = (got - point).norm();
  d[0].z() = 0.3;
  ASSERT_TRUE(TriangulateDetections(rig, d, 0.1, &got));
  EXPECT_GT(pulled, 1.0);
  EXPECT_LT((got - point).norm(), pulled);
}

TEST(Triangulation, RefusesFewerThanTwoCamerasAndPointsBehindThem) {
  const Rig rig = testing::MakeRingRig({0, 900, 0}, 4);
  std::vector<Eigen::Vector3d> d = Detections(rig, {0, 900, 0});
  for (int c = 1; c < 4; ++c) d[c].z() = 0;
  Eigen::Vector3d got(7, 7, 7);
  EXPECT_FALSE(TriangulateDetections(rig, d, 0.1, &got));
  EXPECT_FALSE(TriangulateDetections(rig, {}, 0.1, &got));
  EXPECT_EQ(got, Eigen::Vector3d(7, 7, 7));
  // Two cameras facing each other see a point behind both along their shared axis: parallel rays.
  Rig facing;
  facing.cameras.push_back(testing::LookAtCamera({0, 0, 3000}, {0, 0, 0}, {0, 1, 0}));
  facing.cameras.push_back(testing::LookAtCamera({0, 0, -3000}, {0, 0, 0}, {0, 1, 0}));
  EXPECT_FALSE(TriangulateDetections(facing, Detections(facing, {0, 0, 0}), 0.1, &got));
}

}  // namespace
}  // namespace deepcap
