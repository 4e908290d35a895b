// A node-head DefNet's per-node input: projections into the crop as grid_sample reads them, the
// camera_from_rest rotation of a rigidly posed graph, and relative depths.
#include "learn/node_input.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/error.h"
#include "learn/crop.h"
#include "synthetic_rig.h"

namespace deepcap {
namespace {

Eigen::Matrix3d RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> n(0, 1);
  const Eigen::Vector3d axis(n(*rng), n(*rng), n(*rng));
  return Eigen::AngleAxisd(std::uniform_real_distribution<double>(-3, 3)(*rng), axis.normalized())
      .toRotationMatrix();
}

TEST(NodeInput, BestRotationRecoversARotationAndStaysProper) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 100);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d r = RandomRotation(&rng);
    std::vector<Eigen::Vector3d> from, to;
    for (int i = 0; i < 4; ++i) {
      from.emplace_back(n(rng), n(rng), n(rng));
      to.push_back(r * from.back());
    }
    EXPECT_LT((BestRotation(from, to) - r).norm(), 1e-9);
    // A mirror image: the best proper rotation, not the reflection.
    for (Eigen::Vector3d& p : to) p.x() = -p.x();
    const Eigen::Matrix3d proper = BestRotation(from, to);
    EXPECT_NEAR(proper.determinant(), 1, 1e-9);
    EXPECT_LT((proper.transpose() * proper - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  }
  EXPECT_EQ(BestRotation({}, {}), Eigen::Matrix3d::Identity());
}

// Five nodes on a random template, a chain 0-1-2-3-4 with the chord 0-2: node 4 has one
// neighbour, so its rotation needs the neighbours of node 3 too.
EmbeddedGraph ChainGraph(const std::vector<Eigen::Vector3d>& rest) {
  EmbeddedGraph g;
  g.num_template_vertices = static_cast<int>(rest.size());
  for (int k = 0; k < 5; ++k) {
    g.node_vertex.push_back(2 * k);
    g.node_position.push_back(rest[2 * k]);
  }
  g.edges = {{0, 1}, {0, 2}, {1, 2}, {2, 3}, {3, 4}};
  g.edge_weight.assign(g.edges.size(), 1.0);
  g.RebuildAdjacency();
  return g;
}

TEST(NodeInput, ARigidlyPosedGraphGivesItsRotationProjectionsAndDepths) {
  std::mt19937 rng(12);
  std::normal_distribution<double> n(0, 300);
  std::vector<Eigen::Vector3d> rest;
  for (int i = 0; i < 10; ++i) rest.emplace_back(n(rng), n(rng), n(rng));
  const EmbeddedGraph graph = ChainGraph(rest);
  Camera camera = testing::LookAtCamera({1500, 800, 2500}, {0, 0, 0}, {0, 1, 0});
  camera.k1 = 0.05;
  camera.p2 = 0.001;
  const Eigen::Matrix3d world_from_rest = RandomRotation(&rng);
  const Eigen::Vector3d shift(80, -40, 30);
  std::vector<Eigen::Vector3d> posed;
  for (const Eigen::Vector3d& p : rest) posed.push_back(world_from_rest * p + shift);
  const int size = 64;
  const cv::Matx23d crop_from_image = ComposeAffine(cv::Matx23d(1.1, 0, -2, 0, 1.1, 3),
                                                    CropFromImage(CropBox{300, 120, 500}, size));
  std::vector<float> out(graph.NumNodes() * kNodeInputValues);
  ComputeNodeInputs(graph, posed, camera, crop_from_image, size, out.data());

  const Eigen::Matrix3d expected = camera.cam_from_world.rotation * world_from_rest;
  double mean_depth = 0;
  for (int k = 0; k < 5; ++k) mean_depth += camera.Depth(posed[2 * k]) / 5;
  for (int k = 0; k < 5; ++k) {
    const float* o = out.data() + k * kNodeInputValues;
    const Eigen::Vector2d pixel = camera.Project(posed[2 * k]);
    const cv::Vec2d crop = crop_from_image * cv::Vec3d(pixel.x(), pixel.y(), 1);
    EXPECT_NEAR(o[0], (2 * crop[0] + 1) / size - 1, 1e-5);
    EXPECT_NEAR(o[1], (2 * crop[1] + 1) / size - 1, 1e-5);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(o[2 + 3 * r + c], expected(r, c), 1e-5) << k;
    EXPECT_NEAR(o[11], (camera.Depth(posed[2 * k]) - mean_depth) / 1000, 1e-6);
  }
  posed.pop_back();
  EXPECT_THROW(ComputeNodeInputs(graph, posed, camera, crop_from_image, size, out.data()), Error);
}

TEST(NodeInput, PixelCentresMapToGridSampleCoordinates) {
  // The crop's first and last pixel centres are at -1 + 1/size and 1 - 1/size.
  std::vector<Eigen::Vector3d> rest(10, Eigen::Vector3d(0, 0, 0));
  for (int i = 0; i < 10; ++i) rest[i] = Eigen::Vector3d(i, i * i, 2 * i);
  const EmbeddedGraph graph = ChainGraph(rest);
  Camera camera;
  camera.fx = camera.fy = 100;
  camera.width = camera.height = 100;
  std::vector<Eigen::Vector3d> posed(10, Eigen::Vector3d(0, 0, 1000));
  posed[2] = Eigen::Vector3d(31 * 10, 0, 1000);  // pixel (31, 0): the crop's last column
  const int size = 32;
  std::vector<float> out(graph.NumNodes() * kNodeInputValues);
  ComputeNodeInputs(graph, posed, camera, cv::Matx23d(1, 0, 0, 0, 1, 0), size, out.data());
  EXPECT_NEAR(out[0], -1 + 1.0 / size, 1e-6);
  EXPECT_NEAR(out[1], -1 + 1.0 / size, 1e-6);
  EXPECT_NEAR(out[kNodeInputValues], 1 - 1.0 / size, 1e-6);
}

}  // namespace
}  // namespace deepcap
