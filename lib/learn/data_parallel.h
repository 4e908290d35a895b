// The steps a trainer (PoseNet, DefNet) takes to run data-parallel over the processes of a
// learn/distributed.h group: rank 0 prepares the run folder while the others wait, every process
// starts from rank 0's weights at rank 0's iteration with batch norm over the combined batch,
// and each step's gradients are averaged so that the processes step as one process holding the
// combined batch.
#pragma once

#include <torch/nn/module.h>
#include <Eigen/Core>

#include <ostream>
#include <string>

#include "learn/distributed.h"
#include "learn/resnet.h"

namespace deepcap {

// The processes but rank 0: waits until rank 0 has prepared `run_dir` (rank 0 then calls
// group.Barrier()), and checks that the folder holds its run.json (Error otherwise: the run
// folder must be on a file system every process shares).
void WaitForRunFolder(const Distributed& group, const std::string& run_dir);

// Every process: checks that it starts at rank 0's iteration `start` (Error naming the run
// folder otherwise: it resumed from another checkpoint), takes rank 0's parameters and buffers
// (the head's mean pose, pretrained weights), and synchronises `backbone`'s batch norms.
void StartDataParallel(const Distributed& group, const std::string& run_dir, int start,
                       torch::nn::Module& net, ResNet& backbone, std::ostream& report);

// A step's losses over the samples the energy bridge evaluated.
struct StepTotals {
  double evaluated = 0;   // samples
  double cost = 0;        // their costs, summed
  Eigen::VectorXd terms;  // their per-term costs, summed
  // cost / evaluated, rounded to float as the bridge's loss tensor is.
  double Loss() const;
};

// Sums `totals` over the processes, back-propagates this process's `loss` (the bridge's mean
// over its own evaluated samples) scaled by its share of the evaluated samples, and sums the
// gradients of `net`'s parameters over the processes: the gradients are then those of the mean
// loss over the combined batch (as averaging equal shares would give, without a pass to divide).
// With one process, just loss.backward().
void DataParallelBackward(const Distributed& group, StepTotals* totals, const torch::Tensor& loss,
                          torch::nn::Module& net);

// " (data D ms, network N ms, bridge B ms)" and, with several processes, ", all-reduce A ms"
// inside the parentheses: a step's times for the progress line.
std::string StepTimes(double data_s, double network_s, double bridge_s, double allreduce_s,
                      int ranks);

}  // namespace deepcap
