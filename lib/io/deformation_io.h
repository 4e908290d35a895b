// Per-frame graph deformation parameters (A: Euler ZYX node rotations in radians, T: node
// translations in mm), as JSON:
//   {"format": "deepcap deformation v1", "nodes": K,
//    "frames": {"<frame>": {"A": [a0x, a0y, a0z, a1x, ...], "T": [t0x, t0y, t0z, ...]}}}
// Each array holds 3K numbers, node-major. A frame may omit A or T (zero).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>

namespace deepcap {

struct NodeDeformation {
  Eigen::VectorXd euler;        // 3K
  Eigen::VectorXd translation;  // 3K
};

struct DeformationSequence {
  int num_nodes = 0;
  std::map<int, NodeDeformation> frames;
};

// `expected_nodes` < 0 accepts any node count.
DeformationSequence ReadDeformation(const std::string& path, int expected_nodes = -1);
DeformationSequence ParseDeformation(const std::string& name, const std::string& contents,
                                     int expected_nodes = -1);
void WriteDeformation(const std::string& path, const DeformationSequence& sequence);

}  // namespace deepcap
