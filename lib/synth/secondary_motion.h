// Ground-truth non-rigid deformation beyond skinning for the synthetic studio: every graph node
// carries a damped spring-mass driven by its skinned trajectory, so loose clothing lags, swings
// and settles while skin barely moves.
//   x'' = -w^2 (x - p) - 2 z w (x' - p'),   w = 2 pi f0 sqrt(s_k / 10) (1 + jitter_k)
// p is the node's skinned world position, s_k its rigidity (10 clothing ... 200 skin), z the
// damping ratio. The offset d = x - p is smoothed over graph neighbours, scaled by `strength`,
// clamped, and returned as the canonical node translation T_k = R_sk,k^T d (so Eq. 9-10 with
// A = 0 reproduce it). Deterministic for a seed (the per-node jitter); semi-implicit Euler with
// sub-steps.
#pragma once

#include <cstdint>
#include <vector>

#include "core/rigid_transform.h"
#include "model/embedded_graph.h"

namespace deepcap {

struct SecondaryMotionOptions {
  double strength = 1.0;           // scales the offsets; 0 disables
  double base_frequency_hz = 2.5;  // natural frequency at rigidity 10
  double damping_ratio = 0.3;
  double frequency_jitter = 0.1;  // relative per-node variation, seeded
  double max_offset_mm = 60.0;
  int substeps = 8;
  int smoothing_passes = 2;  // neighbour averaging of the offsets
  uint32_t seed = 1;
};

class SecondaryMotion {
 public:
  SecondaryMotion(const EmbeddedGraph& graph, const SecondaryMotionOptions& options, double fps);

  // Starts again at rest on the next frame's trajectory (a cut in the motion).
  void Reset() { started_ = false; }

  // Advances by one frame. `skinned_nodes`: node positions without deformation (world mm);
  // `node_skinning`: the nodes' skinning transforms (for the canonical frame). Writes T (3K).
  void Step(const std::vector<Eigen::Vector3d>& skinned_nodes,
            const std::vector<RigidTransformd>& node_skinning,
            std::vector<double>* node_translation);

 private:
  const EmbeddedGraph& graph_;
  SecondaryMotionOptions options_;
  double dt_;
  std::vector<double> omega_;
  std::vector<Eigen::Vector3d> position_, velocity_, previous_target_, offset_, smoothed_;
  bool started_ = false;
};

}  // namespace deepcap
