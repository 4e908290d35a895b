#include "layers/global_alignment.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <string>

#include "core/error.h"

namespace deepcap {

GlobalAlignment::GlobalAlignment(int num_landmarks, const std::vector<AlignmentRay>& rays)
    : rays_(rays) {
  for (const AlignmentRay& ray : rays_) {
    if (ray.landmark < 0 || ray.landmark >= num_landmarks) {
      throw Error("GlobalAlignment: ray of landmark " + std::to_string(ray.landmark) +
                  ", expected 0.." + std::to_string(num_landmarks - 1));
    }
    if (!(ray.weight >= 0.0) || !std::isfinite(ray.weight)) {
      throw Error("GlobalAlignment: expected a finite non-negative ray weight, found " +
                  std::to_string(ray.weight));
    }
  }
  Solve(num_landmarks);
}

void GlobalAlignment::Solve(int num_landmarks) {
  // A_m = sum_c sigma (I - D) per landmark; W = sum_m A_m; b = sum sigma (I - D) o.
  per_landmark_.assign(num_landmarks, Eigen::Matrix3d::Zero());
  used_.assign(num_landmarks, false);
  jacobians_.resize(num_landmarks);
  w_.setZero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const AlignmentRay& ray : rays_) {
    if (ray.weight == 0.0) continue;
    const Eigen::Vector3d d = ray.direction.normalized();
    const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - d * d.transpose();
    per_landmark_[ray.landmark] += ray.weight * projector;
    b += ray.weight * projector * ray.origin;
    used_[ray.landmark] = true;
  }
  for (const Eigen::Matrix3d& a_m : per_landmark_) w_ += a_m;

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(w_, Eigen::EigenvaluesOnly);
  const double largest = eigen.eigenvalues()[2];
  const double smallest = eigen.eigenvalues()[0];
  regularized_ = !(largest > 0.0) || smallest < kAlignmentSingularThreshold * largest;
  if (regularized_) w_.diagonal().array() += kAlignmentRegularization;

  const Eigen::Matrix3d w_inverse = w_.inverse();
  offset_ = w_inverse * b;
  for (int m = 0; m < num_landmarks; ++m) jacobians_[m] = -w_inverse * per_landmark_[m];
}

GlobalAlignment GlobalAlignment::FromDetections(
    const Rig& rig, const std::vector<std::vector<Eigen::Vector3d>>& keypoints, int num_landmarks,
    double min_confidence) {
  GlobalAlignment alignment;
  alignment.Reset(rig, keypoints, num_landmarks, min_confidence);
  return alignment;
}

void GlobalAlignment::Reset(const Rig& rig,
                            const std::vector<std::vector<Eigen::Vector3d>>& keypoints,
                            int num_landmarks, double min_confidence) {
  if (static_cast<int>(keypoints.size()) != rig.Size()) {
    throw Error("GlobalAlignment: expected detections for " + std::to_string(rig.Size()) +
                " cameras, found " + std::to_string(keypoints.size()));
  }
  rays_.clear();
  rays_.reserve(rig.Size() * num_landmarks);
  for (int c = 0; c < rig.Size(); ++c) {
    const Camera& camera = rig.cameras[c];
    if (static_cast<int>(keypoints[c].size()) != num_landmarks) {
      throw Error("GlobalAlignment: camera " + camera.name + ": expected " +
                  std::to_string(num_landmarks) + " detections, found " +
                  std::to_string(keypoints[c].size()));
    }
    const Eigen::Vector3d origin = camera.CenterInWorld();
    for (int m = 0; m < num_landmarks; ++m) {
      const Eigen::Vector3d& k = keypoints[c][m];
      // Below the threshold, or not finite: missing.
      const double sigma = !k.allFinite() || k[2] < min_confidence ? 0.0 : k[2];
      if (sigma == 0.0) continue;
      AlignmentRay ray;
      ray.landmark = m;
      ray.origin = origin;
      ray.direction = camera.RayDirectionInWorld(k.head<2>());
      ray.weight = sigma;
      rays_.push_back(ray);
    }
  }
  Solve(num_landmarks);
}

}  // namespace deepcap
