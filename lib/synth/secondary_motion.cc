#include "synth/secondary_motion.h"

#include <cmath>
#include <random>

#include "core/error.h"

namespace deepcap {

SecondaryMotion::SecondaryMotion(const EmbeddedGraph& graph, const SecondaryMotionOptions& options,
                                 double fps)
    : graph_(graph), options_(options) {
  if (!(fps > 0)) throw Error("secondary motion: expected a positive frame rate");
  if (options.substeps < 1) throw Error("secondary motion: expected at least one sub-step");
  dt_ = 1.0 / fps;
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> jitter(-options.frequency_jitter,
                                                options.frequency_jitter);
  omega_.resize(graph.NumNodes());
  for (int k = 0; k < graph.NumNodes(); ++k) {
    const double rigidity =
        graph.node_rigidity.empty() ? 10.0 : std::max(graph.node_rigidity[k], 1.0);
    omega_[k] =
        2 * M_PI * options.base_frequency_hz * std::sqrt(rigidity / 10.0) * (1 + jitter(rng));
  }
}

void SecondaryMotion::Step(const std::vector<Eigen::Vector3d>& skinned_nodes,
                           const std::vector<RigidTransformd>& node_skinning,
                           std::vector<double>* node_translation) {
  const int n = graph_.NumNodes();
  if (!started_) {  // start at rest on the trajectory
    position_ = skinned_nodes;
    velocity_.assign(n, Eigen::Vector3d::Zero());
    previous_target_ = skinned_nodes;
    started_ = true;
  }
  const int steps = options_.substeps;
  const double h = dt_ / steps;
  offset_.resize(n);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d target_velocity = (skinned_nodes[k] - previous_target_[k]) / dt_;
    const double w = omega_[k], z = options_.damping_ratio;
    for (int s = 1; s <= steps; ++s) {
      const Eigen::Vector3d p =
          previous_target_[k] + (skinned_nodes[k] - previous_target_[k]) * (double(s) / steps);
      const Eigen::Vector3d a =
          -w * w * (position_[k] - p) - 2 * z * w * (velocity_[k] - target_velocity);
      velocity_[k] += h * a;
      position_[k] += h * velocity_[k];
    }
    offset_[k] = position_[k] - skinned_nodes[k];
  }
  previous_target_ = skinned_nodes;
  // Neighbour smoothing keeps the offset field coherent, like cloth rather than loose particles.
  for (int pass = 0; pass < options_.smoothing_passes; ++pass) {
    smoothed_ = offset_;
    for (int k = 0; k < n; ++k) {
      const int begin = graph_.neighbor_begin[k], end = graph_.neighbor_begin[k + 1];
      if (begin == end) continue;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int e = begin; e < end; ++e) sum += offset_[graph_.neighbor_node[e]];
      smoothed_[k] = 0.5 * offset_[k] + 0.5 * sum / (end - begin);
    }
    offset_.swap(smoothed_);
  }
  node_translation->resize(3 * n);
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d d = options_.strength * offset_[k];
    const double norm = d.norm();
    if (norm > options_.max_offset_mm) d *= options_.max_offset_mm / norm;
    const Eigen::Vector3d canonical = node_skinning[k].rotation.transpose() * d;
    for (int c = 0; c < 3; ++c) (*node_translation)[3 * k + c] = canonical[c];
  }
}

}  // namespace deepcap
