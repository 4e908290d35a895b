// Batch norm over the processes of a data-parallel run: two ranks (threads on the loopback) each
// holding half of a batch normalise, update their running statistics and back-propagate exactly
// as torch's batch norm does over the whole batch; one process is torch's batch norm.
#include "learn/sync_batch_norm.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "learn/distributed.h"
#include "two_ranks.h"

namespace deepcap {
namespace {

namespace nn = torch::nn;

double MaxDifference(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kDouble) - b.to(torch::kDouble)).abs().max().item<double>();
}

// A batch whose two halves have different statistics (per-half normalisation would show), a
// batch norm with non-trivial affine parameters and running statistics.
struct Problem {
  torch::Tensor x, weights;  // [4, 3, 5, 6]; the loss is sum(y * weights)
  nn::BatchNorm2d bn{nullptr};
  Problem() {
    torch::manual_seed(3);
    x = torch::randn({4, 3, 5, 6});
    x.narrow(0, 2, 2).mul_(3).add_(2);
    weights = torch::randn({4, 3, 5, 6});
    bn = nn::BatchNorm2d(3);
    torch::NoGradGuard no_grad;
    bn->weight.copy_(torch::tensor({0.5, 1.5, -2.0}));
    bn->bias.copy_(torch::tensor({0.1, -0.3, 0.7}));
    bn->running_mean.copy_(torch::tensor({0.2, 0.0, -0.1}));
    bn->running_var.copy_(torch::tensor({1.2, 0.8, 1.0}));
  }
};

nn::BatchNorm2d Copy(const nn::BatchNorm2d& from) {
  nn::BatchNorm2d to(3);
  torch::NoGradGuard no_grad;
  for (const auto& p : from->named_parameters()) to->named_parameters()[p.key()].copy_(p.value());
  for (const auto& b : from->named_buffers()) to->named_buffers()[b.key()].copy_(b.value());
  return to;
}

TEST(SyncBatchNorm, TwoRanksWithHalfTheBatchNormaliseAsTheWholeBatch) {
  // The reference: torch's batch norm over all four samples.
  Problem problem;
  nn::BatchNorm2d whole = Copy(problem.bn);
  const torch::Tensor x = problem.x.clone().requires_grad_();
  const torch::Tensor y = whole->forward(x);
  (y * problem.weights).sum().backward();

  testing::RunTwoRanks([&](const Distributed& group) {
    const int r = group.rank();
    nn::BatchNorm2d bn = Copy(problem.bn);
    const ProcessSum sum = [&](const torch::Tensor& t) {
      group.AllReduceSum(std::vector<at::Tensor>{t});
    };
    const torch::Tensor half = problem.x.narrow(0, 2 * r, 2).clone().requires_grad_();
    const torch::Tensor out = SyncBatchNorm(*bn, half, sum);
    EXPECT_LT(MaxDifference(out, y.narrow(0, 2 * r, 2)), 1e-5);
    // The running statistics of the whole batch (unbiased variance over all 120 values).
    EXPECT_LT(MaxDifference(bn->running_mean, whole->running_mean), 1e-6);
    EXPECT_LT(MaxDifference(bn->running_var, whole->running_var), 1e-6);
    EXPECT_EQ(bn->num_batches_tracked.item<int64_t>(), 1);
    // Each rank's loss is its half's share; their sum is the whole batch's loss.
    (out * problem.weights.narrow(0, 2 * r, 2)).sum().backward();
    EXPECT_LT(MaxDifference(half.grad(), x.grad().narrow(0, 2 * r, 2)), 1e-5);
    // The parameters' gradients are this rank's share (the trainer adds the ranks' shares).
    const torch::Tensor shares = torch::stack({bn->weight.grad(), bn->bias.grad()});
    group.AllReduceSum(std::vector<at::Tensor>{shares});
    EXPECT_LT(MaxDifference(shares[0], whole->weight.grad()), 1e-4);
    EXPECT_LT(MaxDifference(shares[1], whole->bias.grad()), 1e-4);
    // Per-rank statistics would normalise each half by itself: far from the whole's.
    nn::BatchNorm2d alone = Copy(problem.bn);
    EXPECT_GT(MaxDifference(alone->forward(half), y.narrow(0, 2 * r, 2)), 0.1);
  });
}

TEST(SyncBatchNorm, OneProcessIsTorchsBatchNorm) {
  Problem problem;
  nn::BatchNorm2d reference = Copy(problem.bn), synced = Copy(problem.bn);
  const torch::Tensor x1 = problem.x.clone().requires_grad_();
  const torch::Tensor x2 = problem.x.clone().requires_grad_();
  const torch::Tensor y1 = reference->forward(x1);
  const ProcessSum one_process = [](const torch::Tensor&) {};
  const torch::Tensor y2 = SyncBatchNorm(*synced, x2, one_process);
  EXPECT_LT(MaxDifference(y1, y2), 1e-5);
  (y1 * problem.weights).sum().backward();
  (y2 * problem.weights).sum().backward();
  EXPECT_LT(MaxDifference(x1.grad(), x2.grad()), 1e-5);
  EXPECT_LT(MaxDifference(reference->weight.grad(), synced->weight.grad()), 1e-4);
  EXPECT_LT(MaxDifference(reference->bias.grad(), synced->bias.grad()), 1e-4);
  EXPECT_LT(MaxDifference(reference->running_var, synced->running_var), 1e-6);

  // Without a sum, and in eval mode, it is the module's own forward (bit for bit).
  EXPECT_TRUE(SyncBatchNorm(*synced, problem.x, ProcessSum()).equal(synced->forward(problem.x)));
  synced->eval();
  const torch::Tensor running = synced->running_mean.clone();
  EXPECT_TRUE(SyncBatchNorm(*synced, problem.x, one_process).equal(synced->forward(problem.x)));
  EXPECT_TRUE(synced->running_mean.equal(running));
}

}  // namespace
}  // namespace deepcap
