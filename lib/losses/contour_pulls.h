// The data-to-model silhouette term's assignment (the original's, not in the paper): each
// contour pixel of a camera's mask pulls the closest boundary vertex within a radius (px).
// Per camera and vertex it keeps the count, the mean and the spread sum ||p - mean||^2 of the
// pixels pulling the vertex, so sum_p ||p - x||^2 = count ||x - mean||^2 + spread.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/camera.h"

namespace deepcap {

struct ContourPull {
  int count = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double spread = 0.0;
};

class ContourPulls final {
 public:
  // Assigns the contour pixels of camera `camera` to the boundary vertices given their
  // projections (`projected`, one per mesh vertex).
  void Assign(int num_cameras, int camera, const Camera& cam,
              const std::vector<Eigen::Vector2d>& projected, const std::vector<int>& boundary,
              const std::vector<Eigen::Vector2d>& contour, double radius_px);

  // The pull on vertex `vertex` in camera `camera`, or null when no pixel pulls it.
  const ContourPull* Pull(int camera, int vertex) const {
    if (pulls_.empty()) return nullptr;
    const ContourPull& pull = pulls_[camera][vertex];
    return pull.count > 0 ? &pull : nullptr;
  }

 private:
  std::vector<std::vector<ContourPull>> pulls_;  // [camera][vertex]
  std::vector<std::vector<int>> cells_;
};

}  // namespace deepcap
