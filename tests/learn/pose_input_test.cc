// The pose input of a pose-conditioned DefNet: the crop camera against the image camera and the
// crop map, and the rendered channels of a posed cube against ray casting.
#include "learn/pose_input.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/error.h"
#include "learn/crop.h"
#include "synthetic_rig.h"

namespace deepcap {
namespace {

TEST(PoseInput, CropCameraProjectsAsTheImageCameraThenTheCropMap) {
  const Camera camera = testing::LookAtCamera({1500, 800, 2500}, {0, 0, 0}, {0, 1, 0});
  const cv::Matx23d map =
      ComposeAffine(cv::Matx23d(1.1, 0, -2, 0, 1.1, 3), CropFromImage(CropBox{300, 120, 500}, 96));
  const Camera crop = CropCamera(camera, map, 96);
  EXPECT_EQ(crop.width, 96);
  EXPECT_EQ(crop.height, 96);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-400, 400);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const Eigen::Vector2d image = camera.Project(p);
    const cv::Vec2d expected = map * cv::Vec3d(image.x(), image.y(), 1);
    const Eigen::Vector2d got = crop.Project(p);
    EXPECT_NEAR(got.x(), expected[0], 1e-9);
    EXPECT_NEAR(got.y(), expected[1], 1e-9);
  }
  EXPECT_THROW(CropCamera(camera, cv::Matx23d(1, 0.1, 0, 0, 1, 0), 96), Error);
}

// A cube of half side h centred on `centre` at rest, posed by a rotation about its centre and a
// translation.
struct PosedCube {
  double h = 200;
  Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix();
  Eigen::Vector3d translation = Eigen::Vector3d(120, -80, 60);
  Eigen::Vector3d centre = Eigen::Vector3d(30, -50, 900);

  Character Rest() const {
    Character c;
    for (int i = 0; i < 8; ++i)
      c.mesh.vertices.push_back(centre +
                                Eigen::Vector3d(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h));
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      c.mesh.faces.emplace_back(q[0], q[1], q[2]);
      c.mesh.faces.emplace_back(q[0], q[2], q[3]);
    }
    return c;
  }
  Eigen::Vector3d World(const Eigen::Vector3d& rest) const {
    return rotation * (rest - centre) + translation;
  }
  // Where the world ray (o, d) enters the cube grown by `grow`, relative to the cube's centre;
  // false when it misses.
  bool Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double grow,
           Eigen::Vector3d* rest) const {
    const Eigen::Vector3d ol = rotation.transpose() * (o - translation);
    const Eigen::Vector3d dl = rotation.transpose() * d;
    double near = -1e300, far = 1e300;
    for (int k = 0; k < 3; ++k) {
      const double a = (-h * grow - ol[k]) / dl[k], b = (h * grow - ol[k]) / dl[k];
      near = std::max(near, std::min(a, b));
      far = std::min(far, std::max(a, b));
    }
    if (near > far || far < 0) return false;
    *rest = ol + near * dl;
    return true;
  }
};

TEST(PoseInput, ChannelsHoldCoverageAndTheRestPositionSeenAtEachPixel) {
  const PosedCube cube;
  const Character character = cube.Rest();
  std::vector<Eigen::Vector3d> world;
  for (const Eigen::Vector3d& v : character.mesh.vertices) world.push_back(cube.World(v));
  const Camera camera = testing::LookAtCamera({1500, 800, 2500}, {0, 0, 0}, {0, 1, 0});
  std::vector<Eigen::Vector3d> detections;
  for (const Eigen::Vector3d& v : world) {
    const Eigen::Vector2d p = camera.Project(v);
    detections.emplace_back(p.x(), p.y(), 1.0);
  }
  CropBox box;
  ASSERT_TRUE(CropAroundDetections(detections, 0.3, 0.1, &box));
  const int size = 48;
  const cv::Matx23d map =
      ComposeAffine(cv::Matx23d(0.9, 0, 4, 0, 0.9, -3), CropFromImage(box, size));
  const Camera crop = CropCamera(camera, map, size);
  PoseInputRenderer renderer(character);
  const cv::Mat channels = renderer.Render(camera, map, size, world).clone();
  ASSERT_EQ(channels.type(), CV_32FC4);
  ASSERT_EQ(channels.size(), cv::Size(size, size));
  int inside = 0, outside = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const Eigen::Vector3d ray = crop.RayDirectionInWorld({x, y});
      const cv::Vec4f c = channels.at<cv::Vec4f>(y, x);
      Eigen::Vector3d rest;
      if (!cube.Hit(crop.CenterInWorld(), ray, 1.02, &rest)) {
        EXPECT_EQ(c, cv::Vec4f(0, 0, 0, 0)) << x << "," << y;
        ++outside;
      } else if (cube.Hit(crop.CenterInWorld(), ray, 0.98, &rest)) {
        cube.Hit(crop.CenterInWorld(), ray, 1.0, &rest);
        EXPECT_EQ(c[0], 1.0f) << x << "," << y;
        // Normalised by the rest box: centred, the cube's half side is 1.
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k + 1], rest[k] / cube.h, 2e-3) << x << "," << y;
        ++inside;
      }
    }
  }
  EXPECT_GT(inside, size * size / 8);
  EXPECT_GT(outside, size * size / 8);
  EXPECT_THROW(renderer.Render(camera, map, size, {world[0]}), Error);
}

}  // namespace
}  // namespace deepcap
