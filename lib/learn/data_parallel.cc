#include "learn/data_parallel.h"

#include <torch/torch.h>

#include <filesystem>
#include <vector>

#include "core/error.h"

namespace deepcap {

void WaitForRunFolder(const Distributed& group, const std::string& run_dir) {
  group.Barrier();
  if (!std::filesystem::exists(run_dir + "/run.json"))
    throw Error(run_dir + ": rank " + std::to_string(group.rank()) +
                " finds no run.json where rank 0 wrote it; the run folder must be on a file " +
                "system every process shares");
}

void StartDataParallel(const Distributed& group, const std::string& run_dir, int start,
                       torch::nn::Module& net, ResNet& backbone, std::ostream& report) {
  std::vector<double> first = {group.main() ? static_cast<double>(start) : 0.0};
  group.AllReduceSum(&first);
  if (first[0] != start)
    throw Error(run_dir + ": rank " + std::to_string(group.rank()) + " starts at iteration " +
                std::to_string(start) + ", rank 0 at " +
                std::to_string(static_cast<int>(first[0])) +
                "; the run folder must be on a file system every process shares");
  std::vector<torch::Tensor> state = net.parameters();
  for (const torch::Tensor& buffer : net.buffers()) state.push_back(buffer);
  group.Broadcast(state);
  backbone->SynchroniseBatchNorm(
      [&group](const torch::Tensor& t) { group.AllReduceSum(std::vector<at::Tensor>{t}); });
  report << "train: " << group.size() << " processes, batch norm and gradients over all of them\n";
}

double StepTotals::Loss() const {
  return static_cast<double>(static_cast<float>(cost / evaluated));
}

void DataParallelBackward(const Distributed& group, StepTotals* totals, const torch::Tensor& loss,
                          torch::nn::Module& net) {
  if (group.size() == 1) {  // one process: the plain backward pass, the same bytes as before
    loss.backward();
    return;
  }
  const double own = totals->evaluated;
  std::vector<double> sums = {totals->evaluated, totals->cost};
  sums.insert(sums.end(), totals->terms.data(), totals->terms.data() + totals->terms.size());
  group.AllReduceSum(&sums);
  totals->evaluated = sums[0];
  totals->cost = sums[1];
  totals->terms = Eigen::Map<const Eigen::VectorXd>(sums.data() + 2, totals->terms.size());
  // loss = (1/own) sum of own costs; the sum over the processes of (own / evaluated) times its
  // gradient is the gradient of (1/evaluated) sum of every process's costs.
  (loss * (own / totals->evaluated)).backward();
  std::vector<torch::Tensor> gradients;
  for (const torch::Tensor& p : net.parameters()) {
    if (!p.requires_grad()) continue;
    if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
    gradients.push_back(p.grad());
  }
  group.AllReduceSum(gradients);
}

std::string StepTimes(double data_s, double network_s, double bridge_s, double allreduce_s,
                      int ranks) {
  std::string text = " (data " + std::to_string(static_cast<int>(1000 * data_s)) + " ms, network " +
                     std::to_string(static_cast<int>(1000 * network_s)) + " ms, bridge " +
                     std::to_string(static_cast<int>(1000 * bridge_s)) + " ms";
  if (ranks > 1)
    text += ", all-reduce " + std::to_string(static_cast<int>(1000 * allreduce_s)) + " ms";
  return text + ")";
}

}  // namespace deepcap
