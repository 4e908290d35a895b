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

}  // namespace deepcap
