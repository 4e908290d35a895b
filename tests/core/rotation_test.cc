#include "core/rotation.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace deepcap {
namespace {

Eigen::Vector3d RandomVector(std::mt19937* rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

TEST(Rotation, EulerZYXMatchesEigenProduct) {
  std::mt19937 rng(1);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d e = RandomVector(&rng, M_PI);
    const Eigen::Matrix3d expected = (Eigen::AngleAxisd(e[2], Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(e[1], Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(e[0], Eigen::Vector3d::UnitX()))
                                         .toRotationMatrix();
    EXPECT_LT((EulerZYXToRotationMatrix(e.data()) - expected).norm(), 1e-12);
    EXPECT_LT((RotationZ(e[2]) * RotationY(e[1]) * RotationX(e[0]) - expected).norm(), 1e-12);
  }
}

TEST(Rotation, EulerZYXRoundTrip) {
  std::mt19937 rng(2);
  for (int i = 0; i < 50; ++i) {
    Eigen::Vector3d e = RandomVector(&rng, M_PI);
    e[1] = std::clamp(e[1], -1.5, 1.5);
    const Eigen::Vector3d back = RotationMatrixToEulerZYX(EulerZYXToRotationMatrix(e.data()));
    EXPECT_LT((back - e).norm(), 1e-9) << e.transpose();
  }
  // Gimbal lock still reproduces the rotation.
  const Eigen::Vector3d locked(0.3, M_PI / 2, -0.4);
  const Eigen::Matrix3d r = EulerZYXToRotationMatrix(locked.data());
  const Eigen::Vector3d back = RotationMatrixToEulerZYX(r);
  EXPECT_LT((EulerZYXToRotationMatrix(back.data()) - r).norm(), 1e-9);
}

TEST(Rotation, AxisAngleMatchesEigen) {
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d w = RandomVector(&rng, 2.0);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    EXPECT_LT((AxisAngleToRotationMatrix<double>(w) - expected).norm(), 1e-12);
    EXPECT_LT((RotationMatrixToAxisAngle(expected) - w).norm(), 1e-9);
  }
  EXPECT_LT(
      (AxisAngleToRotationMatrix<double>(Eigen::Vector3d::Zero()) - Eigen::Matrix3d::Identity())
          .norm(),
      1e-15);
  // Near pi the inverse must still reproduce the rotation.
  const Eigen::Vector3d near_pi = Eigen::Vector3d(1, 2, 3).normalized() * (M_PI - 1e-9);
  const Eigen::Matrix3d r = AxisAngleToRotationMatrix<double>(near_pi);
  EXPECT_LT((AxisAngleToRotationMatrix<double>(RotationMatrixToAxisAngle(r)) - r).norm(), 1e-8);
}

TEST(Rotation, JetDerivativeAtZeroIsTheCrossProductMatrix) {
  using Jet = ceres::Jet<double, 3>;
  const Vector3<Jet> w(Jet(0.0, 0), Jet(0.0, 1), Jet(0.0, 2));
  const Matrix3<Jet> r = AxisAngleToRotationMatrix<Jet>(w);
  // dR/dw_z at zero is [e_z]x: entry (1, 0) = 1, (0, 1) = -1.
  EXPECT_DOUBLE_EQ(r(1, 0).v[2], 1.0);
  EXPECT_DOUBLE_EQ(r(0, 1).v[2], -1.0);
  EXPECT_DOUBLE_EQ(r(2, 1).v[0], 1.0);
}

TEST(Rotation, EulerJetMatchesFiniteDifferences) {
  using Jet = ceres::Jet<double, 3>;
  const Eigen::Vector3d e(0.3, -0.7, 1.1);
  const Jet ej[3] = {Jet(e[0], 0), Jet(e[1], 1), Jet(e[2], 2)};
  const Matrix3<Jet> r = EulerZYXToRotationMatrix(ej);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d ep = e, em = e;
    ep[k] += h;
    em[k] -= h;
    const Eigen::Matrix3d d =
        (EulerZYXToRotationMatrix(ep.data()) - EulerZYXToRotationMatrix(em.data())) / (2 * h);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(r(i).v[k], d(i), 1e-8);
  }
}

TEST(Rotation, EulerZYXDerivativesMatchJets) {
  std::mt19937 rng(11);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d e = RandomVector(&rng, M_PI);
    using Jet = ceres::Jet<double, 3>;
    const Jet euler[3] = {Jet(e[0], 0), Jet(e[1], 1), Jet(e[2], 2)};
    const Matrix3<Jet> r = EulerZYXToRotationMatrix(euler);
    Eigen::Matrix3d derivatives[3];
    EulerZYXDerivatives(e.data(), derivatives);
    for (int a = 0; a < 3; ++a) {
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
          EXPECT_NEAR(derivatives[a](row, col), r(row, col).v[a], 1e-12)
              << "angle " << a << " entry " << row << "," << col;
    }
  }
}

TEST(Rotation, NearestRotationOfACovarianceIsTheRotationThatMadeIt) {
  std::mt19937 rng(21);
  std::normal_distribution<double> n(0, 1);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(2.1, Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized())
          .toRotationMatrix();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero(), mirrored = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d from(n(rng), n(rng), n(rng));
    covariance += 0.5 * (r * from) * from.transpose();
    mirrored += (r * from).cwiseProduct(Eigen::Vector3d(-1, 1, 1)) * from.transpose();
  }
  EXPECT_LT((NearestRotation(covariance) - r).norm(), 1e-9);
  const Eigen::Matrix3d proper = NearestRotation(mirrored);  // never the reflection
  EXPECT_NEAR(proper.determinant(), 1.0, 1e-9);
  EXPECT_LT((proper.transpose() * proper - Eigen::Matrix3d::Identity()).norm(), 1e-9);
}

}  // namespace
}  // namespace deepcap
