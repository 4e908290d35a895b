// Batch norm over the combined batch of a data-parallel run (synchronised batch norm; see
// learn/distributed.h): in training mode, each process's per-channel statistics are summed over
// the processes, so the normalisation, the running statistics and the gradients are those of one
// process holding every process's samples, and N processes with batch B train exactly as one
// with batch N*B (with per-process statistics they would not: a batch of B normalises otherwise
// than one of N*B). Two small collectives per layer and step: the statistics in the forward pass,
// the sums of the output gradients in the backward pass.
#pragma once

#include <torch/nn/modules/batchnorm.h>

#include <functional>

namespace deepcap {

// Sums a tensor over the processes in place (Distributed::AllReduceSum).
using ProcessSum = std::function<void(const torch::Tensor&)>;

// bn's batch norm of x [B, C, ...]: in training mode with the mean and variance of every
// process's batch, bn's running statistics updated with them as torch's batch norm does (the
// unbiased variance, bn's momentum); bn's own forward in eval mode or when `sum` is empty.
torch::Tensor SyncBatchNorm(torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x,
                            const ProcessSum& sum);

}  // namespace deepcap
