#include "core/quaternion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace deepcap {
namespace {

Eigen::Quaterniond RandomEigenQuaternion(std::mt19937* rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(*rng), n(*rng), n(*rng), n(*rng));
  q.normalize();
  return q;
}

Quaternion<double> FromEigen(const Eigen::Quaterniond& q) {
  return Quaternion<double>(q.w(), q.x(), q.y(), q.z());
}

TEST(Quaternion, MatchesEigen) {
  std::mt19937 rng(4);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Quaterniond a = RandomEigenQuaternion(&rng), b = RandomEigenQuaternion(&rng);
    EXPECT_LT((QuaternionMultiply(FromEigen(a), FromEigen(b)) - FromEigen(a * b)).norm(), 1e-12);
    EXPECT_LT((QuaternionToRotationMatrix(FromEigen(a)) - a.toRotationMatrix()).norm(), 1e-12);
    const Eigen::Vector3d v(0.3 * i, -1.0, 2.0);
    EXPECT_LT((QuaternionRotatePoint(FromEigen(a), v) - a * v).norm(), 1e-12);
    // Shepperd's method recovers q up to sign.
    Quaternion<double> back = RotationMatrixToQuaternion<double>(a.toRotationMatrix());
    if (back.dot(FromEigen(a)) < 0) back = -back;
    EXPECT_LT((back - FromEigen(a)).norm(), 1e-12);
  }
}

TEST(Quaternion, AxisAngleAndConjugate) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const Quaternion<double> q = QuaternionFromAxisAngle<double>(axis, 0.8);
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(0.8, axis));
  EXPECT_LT((q - FromEigen(expected)).norm(), 1e-12);
  const Quaternion<double> identity = QuaternionMultiply(q, QuaternionConjugate(q));
  EXPECT_LT((identity - QuaternionIdentity<double>()).norm(), 1e-12);
}

}  // namespace
}  // namespace deepcap
