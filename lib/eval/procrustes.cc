#include "eval/procrustes.h"

#include <Eigen/LU>
#include <string>

#include "core/error.h"
#include "core/rotation.h"

namespace deepcap {

Similarity AlignSimilarity(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target) {
  if (source.empty() || source.size() != target.size()) {
    throw Error("Procrustes: expected two non-empty point sets of one size, found " +
                std::to_string(source.size()) + " and " + std::to_string(target.size()));
  }
  const double n = static_cast<double>(source.size());
  Eigen::Vector3d mean_source = Eigen::Vector3d::Zero(), mean_target = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < source.size(); ++i) {
    mean_source += source[i];
    mean_target += target[i];
  }
  mean_source /= n;
  mean_target /= n;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // target x source^T
  double source_variance = 0.0;
  for (size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3d s = source[i] - mean_source;
    covariance += (target[i] - mean_target) * s.transpose();
    source_variance += s.squaredNorm();
  }
  covariance /= n;
  source_variance /= n;
  Similarity result;
  if (source_variance <= 0.0) {
    result.translation = mean_target - mean_source;
    return result;
  }
  result.rotation = NearestRotation(covariance);
  // trace(R^T C): the singular values, the weakest negated where R flipped it.
  result.scale = (result.rotation.transpose() * covariance).trace() / source_variance;
  result.translation = mean_target - result.scale * (result.rotation * mean_source);
  return result;
}

}  // namespace deepcap
