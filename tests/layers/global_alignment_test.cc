#include "layers/global_alignment.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "core/error.h"
#include "synthetic_rig.h"

namespace deepcap {
namespace {

constexpr int kLandmarks = 21;

// A body-sized cloud of landmarks x (without translation), rays from a ring of cameras towards
// x + t_true with a little angular noise, random confidences and some zero weights.
struct Scene {
  std::vector<Eigen::Vector3d> x;
  Eigen::Vector3d t_true;
  std::vector<AlignmentRay> rays;
};

Scene MakeScene(int num_cameras, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Scene scene;
  for (int m = 0; m < kLandmarks; ++m) {
    scene.x.emplace_back(300 * uniform(rng), 900 * uniform(rng), 200 * uniform(rng));
  }
  scene.t_true = Eigen::Vector3d(400 * uniform(rng), 1000 + 100 * uniform(rng), 300 * uniform(rng));
  const Rig rig = testing::MakeRingRig(scene.t_true, num_cameras);
  for (const Camera& camera : rig.cameras) {
    for (int m = 0; m < kLandmarks; ++m) {
      AlignmentRay ray;
      ray.landmark = m;
      ray.origin = camera.CenterInWorld();
      const Eigen::Vector3d noise(uniform(rng), uniform(rng), uniform(rng));
      ray.direction = (scene.x[m] + scene.t_true + 20.0 * noise - ray.origin).normalized();
      ray.weight = uniform(rng) < -0.6 ? 0.0 : 0.7 + 0.3 * uniform(rng);
      scene.rays.push_back(ray);
    }
  }
  return scene;
}

// One term of Eq. 3 for Ceres: sqrt(sigma) (x + t - o) x d.
struct RayResidual {
  Eigen::Vector3d x, origin, direction;
  double sqrt_weight;
  template <typename T>
  bool operator()(const T* t, T* residual) const {
    const Vector3<T> v = x.cast<T>() + Eigen::Map<const Vector3<T>>(t) - origin.cast<T>();
    Eigen::Map<Vector3<T>> r(residual);
    r = T(sqrt_weight) * v.cross(direction.cast<T>());
    return true;
  }
};

TEST(GlobalAlignment, ClosedFormIsTheMinimiserOfEq3) {
  double worst = 0.0;  // mm
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Scene scene = MakeScene(14, seed);
    const GlobalAlignment alignment(kLandmarks, scene.rays);
    EXPECT_FALSE(alignment.regularized());
    const Eigen::Vector3d t = alignment.Translation(scene.x);

    Eigen::Vector3d t_ceres = Eigen::Vector3d::Zero();
    ceres::Problem problem;
    for (const AlignmentRay& ray : scene.rays) {
      if (ray.weight == 0.0) continue;
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<RayResidual, 3, 3>(new RayResidual{
              scene.x[ray.landmark], ray.origin, ray.direction, std::sqrt(ray.weight)}),
          nullptr, t_ceres.data());
    }
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.function_tolerance = 1e-16;
    options.gradient_tolerance = 1e-16;
    options.parameter_tolerance = 1e-16;
    options.max_num_iterations = 100;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    EXPECT_LT((t - t_ceres).norm(), 1e-6) << summary.BriefReport();
    worst = std::max(worst, (t - t_ceres).norm());
    // The noisy rays put it near the true translation, and it beats nearby translations.
    EXPECT_LT((t - scene.t_true).norm(), 30.0);
    const double energy = alignment.Energy(scene.x.data(), t);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(energy,
                alignment.Energy(scene.x.data(), Eigen::Vector3d(t + Eigen::Vector3d::Unit(k))));
      EXPECT_LT(energy,
                alignment.Energy(scene.x.data(), Eigen::Vector3d(t - Eigen::Vector3d::Unit(k))));
    }
  }
  std::ostringstream worst_text;
  worst_text << std::scientific << worst;
  RecordProperty("max_distance_to_ceres_mm", worst_text.str());
}

TEST(GlobalAlignment, ExactRaysRecoverTheTranslation) {
  Scene scene = MakeScene(4, 11);
  for (AlignmentRay& ray : scene.rays) {
    ray.direction = (scene.x[ray.landmark] + scene.t_true - ray.origin).normalized();
  }
  const GlobalAlignment alignment(kLandmarks, scene.rays);
  EXPECT_LT((alignment.Translation(scene.x) - scene.t_true).norm(), 1e-8);
}

TEST(GlobalAlignment, JacobianMatchesFiniteDifferencesAndJets) {
  const Scene scene = MakeScene(14, 3);
  const GlobalAlignment alignment(kLandmarks, scene.rays);
  using Jet = ceres::Jet<double, 3>;
  const double h = 1e-3;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (int m = 0; m < kLandmarks; ++m) {
    Eigen::Matrix3d numeric;
    for (int k = 0; k < 3; ++k) {
      std::vector<Eigen::Vector3d> plus = scene.x, minus = scene.x;
      plus[m][k] += h;
      minus[m][k] -= h;
      numeric.col(k) = (alignment.Translation(plus) - alignment.Translation(minus)) / (2 * h);
    }
    EXPECT_LT((alignment.TranslationJacobian(m) - numeric).cwiseAbs().maxCoeff(), 1e-9) << m;
    std::vector<Vector3<Jet>> jets(kLandmarks);
    for (int n = 0; n < kLandmarks; ++n) jets[n] = scene.x[n].cast<Jet>();
    for (int k = 0; k < 3; ++k) jets[m][k].v[k] = 1.0;
    const Vector3<Jet> t = alignment.Translation(jets);
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(t[r].v[k], alignment.TranslationJacobian(m)(r, k), 1e-12);
      }
    }
    sum += alignment.TranslationJacobian(m);
  }
  // Moving all landmarks alike moves t the opposite way: sum_m G_m = -I.
  EXPECT_LT((sum + Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(GlobalAlignment, UnweightedLandmarksDoNotMatter) {
  Scene scene = MakeScene(6, 5);
  for (AlignmentRay& ray : scene.rays) {
    if (ray.landmark == 4) ray.weight = 0.0;
  }
  const GlobalAlignment alignment(kLandmarks, scene.rays);
  EXPECT_FALSE(alignment.Uses(4));
  EXPECT_TRUE(alignment.TranslationJacobian(4).isZero(0.0));
  std::vector<Eigen::Vector3d> moved = scene.x;
  moved[4] += Eigen::Vector3d(100, -50, 30);
  EXPECT_EQ(alignment.Translation(moved), alignment.Translation(scene.x));
}

TEST(GlobalAlignment, NearSingularSystemsAreRegularisedAndFinite) {
  Scene scene = MakeScene(1, 9);
  // One camera, one usable ray: W = sigma (I - d d^T) is singular along the ray.
  for (AlignmentRay& ray : scene.rays) ray.weight = ray.landmark == 2 ? 0.8 : 0.0;
  const GlobalAlignment one_ray(kLandmarks, scene.rays);
  EXPECT_TRUE(one_ray.regularized());
  const Eigen::Vector3d t = one_ray.Translation(scene.x);
  EXPECT_TRUE(t.allFinite());
  // Still on the ray (to the regularisation's precision): the landmark lies on its ray.
  const AlignmentRay& ray = scene.rays[2];
  EXPECT_LT((scene.x[2] + t - ray.origin).cross(ray.direction).norm(), 0.1);
  EXPECT_TRUE(one_ray.TranslationJacobian(2).allFinite());
  // W as used has 1e-5 on its diagonal along the ray.
  EXPECT_NEAR(ray.direction.dot(one_ray.W() * ray.direction), kAlignmentRegularization, 1e-12);

  // No ray at all: t = 0.
  const GlobalAlignment no_rays(kLandmarks, {});
  EXPECT_TRUE(no_rays.regularized());
  EXPECT_EQ(no_rays.Translation(scene.x), Eigen::Vector3d::Zero());

  // Two cameras far apart are fine as they are.
  EXPECT_FALSE(GlobalAlignment(kLandmarks, MakeScene(2, 9).rays).regularized());
}

TEST(GlobalAlignment, FromDetectionsUsesRaysThroughConfidentDetections) {
  const Scene scene = MakeScene(1, 13);
  const Rig rig = testing::MakeRingRig(scene.t_true, 5);
  std::vector<std::vector<Eigen::Vector3d>> keypoints(rig.Size());
  for (int c = 0; c < rig.Size(); ++c) {
    for (int m = 0; m < kLandmarks; ++m) {
      const Eigen::Vector2d pixel =
          rig.cameras[c].Project(Eigen::Vector3d(scene.x[m] + scene.t_true));
      keypoints[c].emplace_back(pixel[0], pixel[1], 0.9);
    }
  }
  // A wild detection below the 0.4 threshold is ignored.
  keypoints[1][3] = Eigen::Vector3d(10, 10, 0.39);
  const GlobalAlignment alignment =
      GlobalAlignment::FromDetections(rig, keypoints, kLandmarks, 0.4);
  EXPECT_EQ(alignment.rays().size(), 5u * kLandmarks - 1);
  EXPECT_LT((alignment.Translation(scene.x) - scene.t_true).norm(), 1e-6);

  keypoints[2].pop_back();
  try {
    GlobalAlignment::FromDetections(rig, keypoints, kLandmarks, 0.4);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("expected 21 detections, found 20"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace deepcap
