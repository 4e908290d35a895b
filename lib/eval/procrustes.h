// Similarity Procrustes (Umeyama 1991): the rotation, uniform scale and translation that best map
// one point set onto another in the least-squares sense, reflections excluded.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace deepcap {

struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1.0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const {
    return scale * (rotation * p) + translation;
  }
};

// Minimises sum_i |s R source_i + t - target_i|^2 with det R = +1. Needs as many points in both
// (at least one; throws Error otherwise). A source with all points equal has no defined rotation
// or scale: identity rotation, scale 1 and the centroid translation are returned.
Similarity AlignSimilarity(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target);

}  // namespace deepcap
