// Data-parallel training over processes and machines: LibTorch's c10d process group with its Gloo
// backend (TCP), joined from the environment that torchrun and SLURM set. Every process trains
// the same model on its own part of each batch; the gradients are averaged over the processes
// (learn/data_parallel.h), so N processes with batch B step as one process with batch N*B.
// Rendezvous (ReadDistributedEnvironment):
//   RANK, WORLD_SIZE (torchrun, or by hand), else SLURM_PROCID, SLURM_NTASKS (srun);
//   MASTER_ADDR (default: the first host of SLURM_JOB_NODELIST / SLURM_NODELIST, else
//   127.0.0.1) and MASTER_PORT (default 29500): rank 0 serves the TCP store there (under
//   torchrun, TORCHELASTIC_USE_AGENT_STORE=True: torchrun's agent serves it);
//   GLOO_SOCKET_IFNAME: the network interface Gloo binds (default: the address the host name
//   resolves to; the loopback when MASTER_ADDR is a loopback address);
//   DEEPCAP_DISTRIBUTED_TIMEOUT_S: how long a process waits for the others (default 1800).
// Without these variables (or with a world of one) there is no group: one process, every
// collective a no-op.
// This header keeps torch and c10d out of its includes.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace at {
class Tensor;
}  // namespace at

namespace deepcap {

struct DistributedEnvironment {
  int rank = 0;
  int size = 1;
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  std::string interface;     // GLOO_SOCKET_IFNAME; empty: by the host name
  std::string source;        // the variables read: "RANK/WORLD_SIZE", "SLURM_PROCID/SLURM_NTASKS"
  bool agent_store = false;  // torchrun's agent serves the store (every rank a client)
  std::string store_prefix;  // the keys' prefix in the store (torchrun: per restart)
  int threads = 0;           // the default torch threads per process (0: every core)
  double timeout_s = 1800;
};

// The environment's rendezvous, read through `get` (std::getenv when empty). Error naming the
// variable for a value that is not a number, a rank outside [0, size), or a rank without a size.
// With several processes, the default threads per process are SLURM_CPUS_PER_TASK, else the
// cores divided by the processes on this machine (LOCAL_WORLD_SIZE, SLURM_NTASKS_PER_NODE).
DistributedEnvironment ReadDistributedEnvironment(
    const std::function<const char*(const char*)>& get = nullptr);

// The first host of a SLURM node list: "node[07-09,12],gpu3" -> "node07".
std::string FirstSlurmHost(const std::string& nodelist);

// One process's membership of the group. Collectives are called by every process in the same
// order; each blocks until all have joined it (an Error after the timeout, or when a process
// ended).
class Distributed final {
 public:
  Distributed();  // one process
  // Joins the group of `environment` (rank 0 serves the store); one process when its size is 1.
  explicit Distributed(const DistributedEnvironment& environment);
  ~Distributed();
  Distributed(const Distributed&) = delete;
  Distributed& operator=(const Distributed&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool main() const { return rank_ == 0; }  // the process that writes the run's files

  // In place: each tensor becomes the sum (mean) of its values over the processes. Tensors of
  // any shapes and devices (Gloo reduces on the CPU: others are copied there and back); one
  // collective per dtype (the tensors flattened into one buffer). Mean: floating point only.
  void AllReduceSum(const std::vector<at::Tensor>& tensors) const;
  void AllReduceMean(const std::vector<at::Tensor>& tensors) const;
  // In place: every process's tensors become those of `root`.
  void Broadcast(const std::vector<at::Tensor>& tensors, int root = 0) const;
  // The same for plain numbers (a step's losses and sample counts), in double.
  void AllReduceSum(std::vector<double>* values) const;
  void Barrier() const;
  // Seconds this process has spent in collectives (waiting for the others included).
  double CollectiveSeconds() const { return seconds_; }

 private:
  struct Group;
  std::unique_ptr<Group> group_;
  int rank_ = 0;
  int size_ = 1;
  mutable double seconds_ = 0;
};

}  // namespace deepcap
