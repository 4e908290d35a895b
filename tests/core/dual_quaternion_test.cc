#include "core/dual_quaternion.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace deepcap {
namespace {

RigidTransformd RandomTransform(std::mt19937* rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(*rng), n(*rng), n(*rng), n(*rng));
  q.normalize();
  return RigidTransformd(q.toRotationMatrix(), Eigen::Vector3d(n(*rng), n(*rng), n(*rng)) * 100);
}

TEST(RigidTransform, ComposeAndInvert) {
  std::mt19937 rng(5);
  const RigidTransformd a = RandomTransform(&rng), b = RandomTransform(&rng);
  const Eigen::Vector3d x(1, 2, 3);
  EXPECT_LT(((a * b) * x - a * (b * x)).norm(), 1e-10);
  EXPECT_LT((a.Inverse() * (a * x) - x).norm(), 1e-10);
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = a.rotation;
  iso.translation() = a.translation;
  EXPECT_LT((a.ToMatrix() - iso.matrix()).norm(), 1e-12);
}

TEST(DualQuaternion, RoundTripAndTransformPoint) {
  std::mt19937 rng(6);
  for (int i = 0; i < 20; ++i) {
    const RigidTransformd t = RandomTransform(&rng);
    const DualQuaternion<double> dq = DualQuaternion<double>::FromRigid(t);
    const Eigen::Vector3d x(i, -2.0 * i, 7.0);
    EXPECT_LT((dq.TransformPoint(x) - t * x).norm(), 1e-9);
    const RigidTransformd back = dq.ToRigid();
    EXPECT_LT((back.rotation - t.rotation).norm(), 1e-12);
    EXPECT_LT((back.translation - t.translation).norm(), 1e-9);
  }
}

TEST(DualQuaternion, BlendWithAntipodalityFix) {
  std::mt19937 rng(7);
  const RigidTransformd t = RandomTransform(&rng);
  DualQuaternion<double> a = DualQuaternion<double>::FromRigid(t);
  DualQuaternion<double> b = a;
  b.real = -b.real;  // the same motion on the other hemisphere
  b.dual = -b.dual;
  DualQuaternion<double> sum;
  sum.real.setZero();
  AccumulateDualQuaternion(a, 0.5, a.real, &sum);
  AccumulateDualQuaternion(b, 0.5, a.real, &sum);
  sum.Normalize();
  const Eigen::Vector3d x(3, 1, -2);
  EXPECT_LT((sum.TransformPoint(x) - t * x).norm(), 1e-9);
}

TEST(DualQuaternion, BlendOfTwoRotationsIsTheHalfwayRotation) {
  // Blending rotations by 0 and 90 degrees about z with equal weights gives 45 degrees.
  const RigidTransformd r0;
  const RigidTransformd r90(
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
      Eigen::Vector3d::Zero());
  DualQuaternion<double> sum;
  sum.real.setZero();
  const auto d0 = DualQuaternion<double>::FromRigid(r0),
             d90 = DualQuaternion<double>::FromRigid(r90);
  AccumulateDualQuaternion(d0, 0.5, d0.real, &sum);
  AccumulateDualQuaternion(d90, 0.5, d0.real, &sum);
  sum.Normalize();
  const Eigen::Vector3d y = sum.TransformPoint(Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR(y[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(y[1], std::sqrt(0.5), 1e-12);
}

TEST(DualQuaternion, WorksWithJets) {
  using Jet = ceres::Jet<double, 1>;
  RigidTransform<Jet> t;
  t.rotation = RotationZ(Jet(0.4, 0));
  t.translation = Vector3<Jet>(Jet(1.0), Jet(2.0), Jet(3.0));
  const auto dq = DualQuaternion<Jet>::FromRigid(t);
  const Vector3<Jet> y = dq.TransformPoint(Vector3<Jet>(Jet(1.0), Jet(0.0), Jet(0.0)));
  EXPECT_NEAR(y[0].a, std::cos(0.4) + 1.0, 1e-12);
  EXPECT_NEAR(y[0].v[0], -std::sin(0.4), 1e-12);
  EXPECT_NEAR(y[1].v[0], std::cos(0.4), 1e-12);
}

}  // namespace
}  // namespace deepcap
