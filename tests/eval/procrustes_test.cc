#include "eval/procrustes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "core/error.h"

namespace deepcap {
namespace {

std::vector<Eigen::Vector3d> SomePoints() {
  return {{0, 0, 0}, {100, 0, 0}, {0, 200, 0}, {0, 0, 300}, {50, -80, 20}, {-30, 60, 90}};
}

TEST(Procrustes, RecoversAKnownSimilarity) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const double scale = 1.7;
  const Eigen::Vector3d translation(10, -20, 500);
  const std::vector<Eigen::Vector3d> source = SomePoints();
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(scale * rotation * p + translation);
  const Similarity s = AlignSimilarity(source, target);
  EXPECT_LT((s.rotation - rotation).norm(), 1e-12);
  EXPECT_NEAR(s.scale, scale, 1e-12);
  EXPECT_LT((s.translation - translation).norm(), 1e-9);
  for (size_t i = 0; i < source.size(); ++i) {
    EXPECT_LT((s.Apply(source[i]) - target[i]).norm(), 1e-9);
  }
}

TEST(Procrustes, ExcludesReflections) {
  const std::vector<Eigen::Vector3d> source = SomePoints();
  std::vector<Eigen::Vector3d> mirrored;
  for (const auto& p : source) mirrored.push_back(Eigen::Vector3d(-p.x(), p.y(), p.z()));
  const Similarity s = AlignSimilarity(source, mirrored);
  EXPECT_NEAR(s.rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT((s.rotation * s.rotation.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Procrustes, RejectsMismatchedSets) {
  EXPECT_THROW(AlignSimilarity({}, {}), Error);
  EXPECT_THROW(AlignSimilarity({{0, 0, 0}}, {{0, 0, 0}, {1, 1, 1}}), Error);
}

TEST(Procrustes, DegenerateSourceOnlyTranslates) {
  const Similarity s = AlignSimilarity({{1, 1, 1}, {1, 1, 1}}, {{0, 0, 0}, {2, 4, 6}});
  EXPECT_EQ(s.scale, 1.0);
  EXPECT_LT((s.translation - Eigen::Vector3d(0, 1, 2)).norm(), 1e-12);
}

}  // namespace
}  // namespace deepcap
