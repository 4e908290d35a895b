#include "model/camera.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <random>

namespace deepcap {
namespace {

// A camera looking roughly at the origin from ~3 m, with a random orientation perturbation.
Camera RandomCamera(std::mt19937* rng, bool distortion) {
  std::uniform_real_distribution<double> u(-1, 1);
  Camera camera;
  camera.name = "c";
  camera.width = 1920;
  camera.height = 1080;
  camera.fx = 1500 + 100 * u(*rng);
  camera.fy = camera.fx * (1 + 0.01 * u(*rng));
  camera.cx = 960 + 20 * u(*rng);
  camera.cy = 540 + 20 * u(*rng);
  if (distortion) {
    camera.k1 = 0.2 * u(*rng);
    camera.k2 = 0.05 * u(*rng);
    camera.p1 = 0.01 * u(*rng);
    camera.p2 = 0.01 * u(*rng);
    camera.k3 = 0.02 * u(*rng);
    camera.k4 = 0.05 * u(*rng);
    camera.k5 = 0.02 * u(*rng);
    camera.k6 = 0.01 * u(*rng);
  }
  const Eigen::Vector3d axis = Eigen::Vector3d(u(*rng), u(*rng), u(*rng)).normalized();
  camera.cam_from_world.rotation = Eigen::AngleAxisd(0.5 * u(*rng), axis).matrix();
  camera.cam_from_world.translation = Eigen::Vector3d(200 * u(*rng), 200 * u(*rng), 3000);
  return camera;
}

std::vector<Eigen::Vector3d> RandomPoints(std::mt19937* rng, int count) {
  std::uniform_real_distribution<double> u(-800, 800);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) points.emplace_back(u(*rng), u(*rng), u(*rng));
  return points;
}

TEST(CameraTest, ProjectAgreesWithOpenCv) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    const Camera camera = RandomCamera(&rng, trial % 4 != 0);
    const std::vector<Eigen::Vector3d> points = RandomPoints(&rng, 50);
    std::vector<cv::Point3d> cv_points;
    for (const Eigen::Vector3d& p : points) cv_points.emplace_back(p[0], p[1], p[2]);
    cv::Mat rotation(3, 3, CV_64F), rvec;
    for (int i = 0; i < 9; ++i)
      rotation.at<double>(i / 3, i % 3) = camera.cam_from_world.rotation(i / 3, i % 3);
    cv::Rodrigues(rotation, rvec);
    const Eigen::Vector3d& t = camera.cam_from_world.translation;
    const cv::Mat tvec = (cv::Mat_<double>(3, 1) << t[0], t[1], t[2]);
    const cv::Mat k =
        (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    const cv::Mat dist(camera.DistortionCoefficients(), true);  // all 8, OpenCV's order
    std::vector<cv::Point2d> cv_pixels;
    cv::projectPoints(cv_points, rvec, tvec, k, dist, cv_pixels);
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d pixel = camera.Project(points[i]);
      EXPECT_NEAR(pixel[0], cv_pixels[i].x, 1e-9) << trial << " " << i;
      EXPECT_NEAR(pixel[1], cv_pixels[i].y, 1e-9) << trial << " " << i;
    }
  }
}

TEST(CameraTest, RayThroughProjectionPassesThroughPoint) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Camera camera = RandomCamera(&rng, trial % 2 == 0);
    const Eigen::Vector3d center = camera.CenterInWorld();
    for (const Eigen::Vector3d& point : RandomPoints(&rng, 50)) {
      const Eigen::Vector3d ray = camera.RayDirectionInWorld(camera.Project(point));
      EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
      const Eigen::Vector3d to_point = point - center;
      EXPECT_GT(ray.dot(to_point), 0);  // in front, not behind
      const double distance = (to_point - ray.dot(to_point) * ray).norm();
      EXPECT_LT(distance, 1e-6) << "trial " << trial << " k1 " << camera.k1;
    }
  }
}

// EasyMocap calibrations carry strong terms (k2 down to -7.1, |p1|, |p2| up to 0.037): inside
// the region where the model is invertible, Unproject inverts Distort to 1e-10.
TEST(CameraTest, UnprojectInvertsStrongDistortion) {
  Camera camera;
  camera.fx = camera.fy = 1200;
  camera.cx = 640;
  camera.cy = 360;
  camera.SetDistortionCoefficients({0.6, -7.1, 0.037, -0.03, 9.0});
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 1.0);
    const Eigen::Vector2d n = camera.Unproject(camera.ProjectFromCamera<double>(p));
    EXPECT_NEAR(n[0], p[0], 1e-10) << i;
    EXPECT_NEAR(n[1], p[1], 1e-10) << i;
  }
}

TEST(CameraTest, DistortionCoefficientsRoundTripInOpenCvOrder) {
  Camera camera;
  camera.SetDistortionCoefficients({1, 2, 3, 4, 5, 6, 7, 8});
  EXPECT_EQ(camera.k1, 1);
  EXPECT_EQ(camera.p1, 3);
  EXPECT_EQ(camera.k3, 5);
  EXPECT_EQ(camera.k6, 8);
  EXPECT_EQ(camera.DistortionCoefficients(), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8}));
  camera.SetDistortionCoefficients({0.1, 0.2, 0.3, 0.4});
  EXPECT_EQ(camera.DistortionCoefficients(), (std::vector<double>{0.1, 0.2, 0.3, 0.4, 0, 0, 0, 0}));
  EXPECT_TRUE(camera.HasDistortion());
  camera.SetDistortionCoefficients({});
  EXPECT_FALSE(camera.HasDistortion());
  EXPECT_THROW(camera.SetDistortionCoefficients({1, 2, 3}), std::invalid_argument);
}

TEST(CameraTest, ProjectJacobianMatchesAutodiff) {
  using Jet = ceres::Jet<double, 3>;
  std::mt19937 rng(23);
  for (int trial = 0; trial < 10; ++trial) {
    const Camera camera = RandomCamera(&rng, true);
    for (const Eigen::Vector3d& point : RandomPoints(&rng, 10)) {
      Vector3<Jet> point_jet;
      for (int k = 0; k < 3; ++k) point_jet[k] = Jet(point[k], k);
      const Eigen::Matrix<Jet, 2, 1> pixel_jet = camera.Project(point_jet);
      const Eigen::Matrix<double, 2, 3> jacobian = camera.ProjectJacobian(point);
      for (int r = 0; r < 2; ++r) {
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(jacobian(r, k), pixel_jet[r].v[k], 1e-9 * (1 + std::abs(jacobian(r, k))))
              << "trial " << trial << " row " << r << " coordinate " << k;
        }
      }
    }
  }
}

TEST(CameraTest, CenterInWorldAndDepth) {
  std::mt19937 rng(5);
  const Camera camera = RandomCamera(&rng, true);
  const Eigen::Vector3d center = camera.CenterInWorld();
  // The centre maps to the camera origin.
  EXPECT_LT((camera.cam_from_world * center).norm(), 1e-9);
  EXPECT_NEAR(camera.Depth(center), 0.0, 1e-9);
  // A point 1 m along the optical axis (camera z in world) has depth 1000.
  const Eigen::Vector3d axis_in_world = camera.cam_from_world.rotation.transpose().col(2);
  EXPECT_NEAR(camera.Depth(center + 1000 * axis_in_world), 1000.0, 1e-9);
  const Eigen::Vector2d principal = camera.Project(Eigen::Vector3d(center + 1000 * axis_in_world));
  EXPECT_NEAR(principal[0], camera.cx, 1e-9);
  EXPECT_NEAR(principal[1], camera.cy, 1e-9);
}

TEST(CameraTest, KRoundTripsThroughSetK) {
  Camera camera;
  Eigen::Matrix3d k;
  k << 1000, 0.5, 640, 0, 1001, 360, 0, 0, 1;
  camera.SetK(k);
  EXPECT_EQ(camera.K(), k);
}

TEST(CameraTest, JetDerivativesMatchFiniteDifferences) {
  using Jet = ceres::Jet<double, 3>;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Camera camera = RandomCamera(&rng, true);
    for (const Eigen::Vector3d& point : RandomPoints(&rng, 10)) {
      Vector3<Jet> point_jet;
      for (int k = 0; k < 3; ++k) point_jet[k] = Jet(point[k], k);
      const Eigen::Matrix<Jet, 2, 1> pixel_jet = camera.Project(point_jet);
      const Eigen::Vector2d pixel = camera.Project(point);
      EXPECT_NEAR(pixel_jet[0].a, pixel[0], 1e-12);
      EXPECT_NEAR(pixel_jet[1].a, pixel[1], 1e-12);
      constexpr double kStep = 1e-3;  // mm; central differences, error ~ step^2
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d plus = point, minus = point;
        plus[k] += kStep;
        minus[k] -= kStep;
        const Eigen::Vector2d numeric =
            (camera.Project(plus) - camera.Project(minus)) / (2 * kStep);
        for (int r = 0; r < 2; ++r) {
          EXPECT_NEAR(pixel_jet[r].v[k], numeric[r], 1e-6 * (1 + std::abs(numeric[r])))
              << "trial " << trial << " row " << r << " coordinate " << k;
        }
      }
    }
  }
}

}  // namespace
}  // namespace deepcap
