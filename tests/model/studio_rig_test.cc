#include "model/studio_rig.h"

#include <gtest/gtest.h>

#include <Eigen/LU>  // determinant
#include <cmath>
#include <set>

namespace deepcap {
namespace {

// The 8 corners of a 0.6 x 1.8 x 0.4 m box standing on the floor (y = 0) under `target`.
std::vector<Eigen::Vector3d> PersonBoxCorners(const Eigen::Vector3d& target) {
  std::vector<Eigen::Vector3d> corners;
  for (double x : {-300.0, 300.0})
    for (double y : {0.0, 1800.0})
      for (double z : {-200.0, 200.0}) corners.emplace_back(target.x() + x, y, target.z() + z);
  return corners;
}

TEST(StudioRigTest, DefaultRigFramesAStandingPersonInEveryCamera) {
  const StudioRigOptions options;
  const Rig rig = MakeStudioRig(options);
  ASSERT_EQ(rig.Size(), 14);
  std::set<std::string> names;
  int num_low = 0, num_high = 0;
  for (const Camera& camera : rig.cameras) {
    SCOPED_TRACE(camera.name);
    names.insert(camera.name);
    EXPECT_EQ(camera.width, 1285);
    EXPECT_EQ(camera.height, 940);
    // The target projects to the principal point, a few pixels from the image centre.
    const Eigen::Vector2d target_px = camera.Project(options.target_in_world);
    EXPECT_NEAR(target_px.x(), (camera.width - 1) / 2.0, 3.0);
    EXPECT_NEAR(target_px.y(), (camera.height - 1) / 2.0, 3.0);
    EXPECT_NEAR(target_px.x(), camera.cx, 1e-9);
    EXPECT_NEAR(target_px.y(), camera.cy, 1e-9);
    EXPECT_GT(camera.Depth(options.target_in_world), 0.0);
    for (const Eigen::Vector3d& corner : PersonBoxCorners(options.target_in_world)) {
      const Eigen::Vector2d px = camera.Project(corner);
      EXPECT_GT(camera.Depth(corner), 0.0);
      // Inside [0, W) x [0, H) with a margin (the default rig leaves about 50 px above the head
      // in the low cameras), so limbs and a slightly taller person still fit.
      constexpr double kMargin = 20.0;
      EXPECT_GE(px.x(), kMargin);
      EXPECT_LT(px.x(), camera.width - kMargin);
      EXPECT_GE(px.y(), kMargin);
      EXPECT_LT(px.y(), camera.height - kMargin);
    }
    // Upright: the head (higher y) is above the feet in the image.
    const Eigen::Vector2d feet = camera.Project(Eigen::Vector3d(0, 0, 0));
    const Eigen::Vector2d head = camera.Project(Eigen::Vector3d(0, 1800, 0));
    EXPECT_LT(head.y(), feet.y());
    EXPECT_NEAR(head.x(), feet.x(), 1e-6);
    // A proper rotation.
    const Eigen::Matrix3d& r = camera.cam_from_world.rotation;
    EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    // On one of the two rings.
    const Eigen::Vector3d centre = camera.CenterInWorld();
    const double horizontal = std::hypot(centre.x() - options.target_in_world.x(),
                                         centre.z() - options.target_in_world.z());
    EXPECT_NEAR(horizontal, options.radius_mm, 1e-6);
    if (std::abs(centre.y() - options.low_height_mm) < 1e-6) ++num_low;
    if (std::abs(centre.y() - options.high_height_mm) < 1e-6) ++num_high;
  }
  EXPECT_EQ(num_low, 7);
  EXPECT_EQ(num_high, 7);
  EXPECT_EQ(names.size(), 14u);
  EXPECT_EQ(rig.cameras.front().name, "cam00");
  EXPECT_EQ(rig.cameras.back().name, "cam13");
  EXPECT_EQ(rig.Find("cam07"), 7);
}

TEST(StudioRigTest, CamerasAlternateRingsAndCoverTheAzimuthEvenly) {
  StudioRigOptions options;
  options.target_in_world = Eigen::Vector3d(250.0, 1000.0, -400.0);
  const Rig rig = MakeStudioRig(options);
  for (int c = 0; c < rig.Size(); ++c) {
    const Eigen::Vector3d centre = rig.cameras[c].CenterInWorld();
    EXPECT_NEAR(centre.y(), c % 2 ? options.high_height_mm : options.low_height_mm, 1e-6);
    // Even and odd cameras interleave: camera c sits at azimuth 2 pi c / n.
    const double azimuth = std::atan2(centre.x() - options.target_in_world.x(),
                                      centre.z() - options.target_in_world.z());
    const double expected = 2.0 * M_PI * c / rig.Size();
    EXPECT_NEAR(std::remainder(azimuth - expected, 2.0 * M_PI), 0.0, 1e-9) << "camera " << c;
  }
}

TEST(StudioRigTest, OddCameraCountAndOptionsAreHonoured) {
  StudioRigOptions options;
  options.num_cameras = 5;
  options.width = 640;
  options.height = 480;
  options.fx = 600;
  options.fy = 610;
  options.cx_offset_px = 0;
  options.cy_offset_px = 0;
  options.k1 = -0.1;
  options.k2 = 0.01;
  const Rig rig = MakeStudioRig(options);
  ASSERT_EQ(rig.Size(), 5);
  for (const Camera& camera : rig.cameras) {
    EXPECT_EQ(camera.width, 640);
    EXPECT_EQ(camera.fy, 610);
    EXPECT_EQ(camera.cx, 319.5);
    EXPECT_EQ(camera.cy, 239.5);
    EXPECT_EQ(camera.k1, -0.1);
    EXPECT_EQ(camera.k2, 0.01);
    // Distortion is zero at the principal point, so the target is still at its pixel.
    EXPECT_LT((camera.Project(options.target_in_world) - Eigen::Vector2d(319.5, 239.5)).norm(),
              1e-9);
  }
  // Three low cameras 120 degrees apart, two high ones 180 degrees apart, turned by 90 degrees.
  auto azimuth = [&](int c) {
    const Eigen::Vector3d o = rig.cameras[c].CenterInWorld() - options.target_in_world;
    return std::atan2(o.x(), o.z());
  };
  EXPECT_NEAR(azimuth(0), 0.0, 1e-9);
  EXPECT_NEAR(azimuth(2), 2.0 * M_PI / 3, 1e-9);
  EXPECT_NEAR(azimuth(4), -2.0 * M_PI / 3, 1e-9);
  EXPECT_NEAR(azimuth(1), M_PI / 2, 1e-9);
  EXPECT_NEAR(azimuth(3), -M_PI / 2, 1e-9);
  EXPECT_TRUE(MakeStudioRig(StudioRigOptions{0}).cameras.empty());
}

TEST(StudioRigTest, LookAtCameraAxes) {
  const Eigen::Vector3d eye(0, 1000, 3000), target(0, 1000, 0);
  const Camera camera =
      LookAtCamera(eye, target, Eigen::Vector3d::UnitY(), 100, 80, 90, 91, 49.5, 39.5);
  EXPECT_LT((camera.CenterInWorld() - eye).norm(), 1e-9);
  // Looking along -z with y up: camera x is world +x (to the right when
  // facing -z), camera y is world -y.
  const Eigen::Matrix3d expected = (Eigen::Matrix3d() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  EXPECT_LT((camera.cam_from_world.rotation - expected).norm(), 1e-12);
  EXPECT_LT((camera.Project(target) - Eigen::Vector2d(49.5, 39.5)).norm(), 1e-9);
  // A point above the target is above the image centre, one to world +x is to the right.
  EXPECT_LT(camera.Project(Eigen::Vector3d(0, 1100, 0)).y(), 39.5);
  EXPECT_GT(camera.Project(Eigen::Vector3d(100, 1000, 0)).x(), 49.5);
  EXPECT_EQ(camera.fx, 90);
  EXPECT_EQ(camera.fy, 91);
  EXPECT_EQ(camera.k1, 0);
}

}  // namespace
}  // namespace deepcap
