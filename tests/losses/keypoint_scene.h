// A synthetic capture of the DDC character for the loss tests and benchmarks: the ring of 14
// cameras of synthetic_rig.h looking at the character, a random ground-truth pose and its
// detections (projections, optionally with noise and some confidences
// below the 0.4 threshold). Everything is seeded.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "losses/observations.h"
#include "model/camera.h"
#include "model/character.h"
#include "model/kinematics.h"
#include "model/landmarks.h"
#include "synthetic_rig.h"

namespace deepcap::testing {

inline std::vector<Eigen::Vector3d> PosedLandmarks(const Character& character,
                                                   const Eigen::VectorXd& dofs) {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(character.skeleton, dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d> landmarks;
  LandmarkPositions(character.skeleton, character.landmarks, world_from_joint, &landmarks);
  return landmarks;
}

inline Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

// The rest pose with every DOF moved by up to +-`amplitude` (DOF units; translations are m).
inline Eigen::VectorXd RandomPose(const Character& character, double amplitude, std::mt19937* rng) {
  std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
  Eigen::VectorXd dofs = character.rest_dofs;
  for (int d = 0; d < dofs.size(); ++d) dofs[d] += uniform(*rng);
  return dofs;
}

// Detections of `landmarks` (world) in every camera: projection + Gaussian noise (px); each
// detection gets a confidence in [0.4, 1], or, with probability `low_fraction`, in [0, 0.4).
inline FrameObservations Detect(const Rig& rig, const std::vector<Eigen::Vector3d>& landmarks,
                                double noise_px, double low_fraction, std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  FrameObservations observations;
  for (const Camera& camera : rig.cameras) {
    std::vector<Eigen::Vector3d> keypoints;
    for (const Eigen::Vector3d& p : landmarks) {
      const Eigen::Vector2d pixel = camera.Project(p);
      double confidence = 0.4 + 0.6 * unit(*rng);
      if (unit(*rng) < low_fraction) confidence = 0.3999 * unit(*rng);
      keypoints.emplace_back(pixel[0] + noise_px * noise(*rng), pixel[1] + noise_px * noise(*rng),
                             confidence);
    }
    observations.keypoints.push_back(keypoints);
  }
  return observations;
}

}  // namespace deepcap::testing
