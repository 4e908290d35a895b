// A sequence of DOF vectors (Skeletool .motion semantics: translations in m through weight 1000,
// angles in radians).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace deepcap {

struct Motion {
  std::vector<int> frame_ids;           // as written in the file
  std::vector<Eigen::VectorXd> frames;  // one DOF vector per frame
  double fps = 0.0;                     // 0 when unknown

  int NumFrames() const { return static_cast<int>(frames.size()); }
  int NumDofs() const { return frames.empty() ? 0 : static_cast<int>(frames[0].size()); }
};

// The per-DOF mean of `motion`'s frames (empty for an empty motion).
Eigen::VectorXd MeanDofs(const Motion& motion);

// Every frame of `motion` with each DOF but `kept` replaced by `mean`: e.g. a mean pose placed
// with each frame's own root translation and rotation (kept = RootChainDofs).
Motion WithMeanPose(const Motion& motion, const Eigen::VectorXd& mean,
                    const std::vector<int>& kept);

}  // namespace deepcap
