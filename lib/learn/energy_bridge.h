// The Ceres -> LibTorch bridge. The loss of a batch of network outputs is the mean over its
// samples of each sample's FrameEnergy cost, evaluated by an EnergyPool (one energy per worker
// thread, in parallel); its backward pass returns each sample's J^T r from the same evaluation.
// No loss is re-implemented in torch: the Ceres functors MVBL solves with are the training loss.
// Outputs may be float or double, on any device (they are evaluated on the CPU in double).
#pragma once

#include <ATen/core/Tensor.h>

#include <vector>

#include "losses/energy_pool.h"

namespace deepcap {

// How a row of network outputs maps onto a sample's parameters: column j is entry indices[j] of
// the gradient layout over `groups` (FrameParameters' order); the sample's own values stand for
// the entries no column names. PoseNet: groups = kDofsGroup, indices = the DOFs it regresses.
struct BridgeLayout {
  unsigned groups = kDofsGroup;
  std::vector<int> indices;
  // Training: a sample whose energy cannot be evaluated (e.g. a landmark behind a camera at an
  // early, wild network output) is left out of the loss and the gradient (its error stays in the
  // evaluation) instead of ending the step; the loss is then the mean over the other samples.
  bool skip_failed_samples = false;
};

struct BridgeResult {
  BatchEvaluation evaluation;  // per-sample costs, gradients, per-term costs
};

// loss = 1/B sum_s cost_s(outputs[s]) as a 0-dim tensor of outputs' type, differentiable w.r.t.
// `outputs` [B, indices.size()]. `samples` give each sample's observations and the values of the
// parameters the outputs do not set. Throws Error naming the sample when an energy cannot be
// evaluated (unless skip_failed_samples; then only when none can). `result` (may be null)
// receives the evaluation.
at::Tensor EnergyLoss(const at::Tensor& outputs, const std::vector<EnergySample>& samples,
                      const BridgeLayout& layout, EnergyPool* pool, BridgeResult* result = nullptr);

}  // namespace deepcap
