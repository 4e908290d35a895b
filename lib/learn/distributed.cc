#include "learn/distributed.h"

#include <torch/torch.h>
#include <torch/csrc/distributed/c10d/PrefixStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <map>
#include <thread>

#include "core/error.h"
#include "core/stopwatch.h"

namespace deepcap {
namespace {

// The first line of an exception's message (c10's carry a backtrace).
std::string FirstLine(const std::string& what) { return what.substr(0, what.find('\n')); }

bool IsLoopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

// The tensors grouped by dtype, each group flattened into one buffer for `collective`, then
// copied back.
void Flattened(const std::vector<at::Tensor>& tensors,
               const std::function<void(const torch::Tensor&)>& collective) {
  std::map<c10::ScalarType, std::vector<torch::Tensor>> groups;
  for (const at::Tensor& t : tensors) {
    if (!t.defined()) throw Error("distributed: expected defined tensors");
    groups[t.scalar_type()].push_back(t);
  }
  for (auto& [type, group] : groups) {
    if (group.size() == 1 && group[0].is_contiguous() && group[0].device().is_cpu()) {
      collective(group[0]);
      continue;
    }
    std::vector<torch::Tensor> flat;
    for (const torch::Tensor& t : group) flat.push_back(t.reshape({-1}));
    torch::Tensor buffer = torch::cat(flat).to(torch::kCPU);
    collective(buffer);
    int64_t offset = 0;
    for (const torch::Tensor& t : group) {
      t.copy_(buffer.narrow(0, offset, t.numel()).view_as(t));
      offset += t.numel();
    }
  }
}

}  // namespace

DistributedEnvironment ReadDistributedEnvironment(
    const std::function<const char*(const char*)>& get) {
  auto value = [&](const char* name) -> std::string {
    const char* v = get ? get(name) : std::getenv(name);
    return v ? v : "";
  };
  auto number = [&](const char* name) -> double {
    const std::string text = value(name);
    size_t used = 0;
    double parsed = 0;
    try {
      parsed = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size())
      throw Error(std::string(name) + ": expected a number, found '" + text + "'");
    return parsed;
  };
  auto integer = [&](const char* name) -> int {
    const double parsed = number(name);
    if (parsed != static_cast<int>(parsed))
      throw Error(std::string(name) + ": expected an integer, found '" + value(name) + "'");
    return static_cast<int>(parsed);
  };

  DistributedEnvironment e;
  const bool torchrun = !value("RANK").empty() || !value("WORLD_SIZE").empty();
  if (torchrun) {
    if (value("RANK").empty() || value("WORLD_SIZE").empty())
      throw Error("RANK, WORLD_SIZE: expected both (a process's rank and the process count)");
    e.rank = integer("RANK");
    e.size = integer("WORLD_SIZE");
    e.source = "RANK/WORLD_SIZE";
  } else if (!value("SLURM_PROCID").empty() && !value("SLURM_NTASKS").empty()) {
    e.rank = integer("SLURM_PROCID");
    e.size = integer("SLURM_NTASKS");
    e.source = "SLURM_PROCID/SLURM_NTASKS";
  }
  if (e.size < 1 || e.rank < 0 || e.rank >= e.size)
    throw Error(e.source + ": expected a rank in [0, " + std::to_string(e.size) + "), found " +
                std::to_string(e.rank) + " of " + std::to_string(e.size));
  if (!value("MASTER_ADDR").empty()) {
    e.master_addr = value("MASTER_ADDR");
  } else if (!value("SLURM_JOB_NODELIST").empty()) {
    e.master_addr = FirstSlurmHost(value("SLURM_JOB_NODELIST"));
  } else if (!value("SLURM_NODELIST").empty()) {
    e.master_addr = FirstSlurmHost(value("SLURM_NODELIST"));
  }
  if (!value("MASTER_PORT").empty()) {
    e.master_port = integer("MASTER_PORT");
    if (e.master_port < 1 || e.master_port > 65535)
      throw Error("MASTER_PORT: expected a port in [1, 65535], found " + value("MASTER_PORT"));
  }
  e.interface = value("GLOO_SOCKET_IFNAME");
  e.agent_store = value("TORCHELASTIC_USE_AGENT_STORE") == "True";
  if (e.agent_store) e.store_prefix = "deepcap/" + value("TORCHELASTIC_RESTART_COUNT") + "/";
  if (!value("DEEPCAP_DISTRIBUTED_TIMEOUT_S").empty()) {
    e.timeout_s = number("DEEPCAP_DISTRIBUTED_TIMEOUT_S");
    if (!(e.timeout_s > 0))
      throw Error("DEEPCAP_DISTRIBUTED_TIMEOUT_S: expected a positive number of seconds");
  }
  if (e.size > 1) {
    if (!value("SLURM_CPUS_PER_TASK").empty()) {
      e.threads = std::max(1, integer("SLURM_CPUS_PER_TASK"));
    } else {
      // Processes on this machine: all of them when they meet on the loopback.
      int local = IsLoopback(e.master_addr) ? e.size : 1;
      if (!value("LOCAL_WORLD_SIZE").empty()) {
        local = integer("LOCAL_WORLD_SIZE");
      } else if (!value("SLURM_NTASKS_PER_NODE").empty()) {
        local = integer("SLURM_NTASKS_PER_NODE");
      }
      const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
      e.threads = std::max(1, cores / std::max(1, local));
    }
  }
  return e;
}

std::string FirstSlurmHost(const std::string& nodelist) {
  std::string host;
  size_t i = 0;
  while (i < nodelist.size() && nodelist[i] != ',' && nodelist[i] != '[') host += nodelist[i++];
  if (i < nodelist.size() && nodelist[i] == '[') {
    ++i;
    while (i < nodelist.size() && std::isdigit(static_cast<unsigned char>(nodelist[i])))
      host += nodelist[i++];
    while (i < nodelist.size() && nodelist[i] != ']') ++i;
    // A suffix after the range ("node[1-4]-ib").
    for (++i; i < nodelist.size() && nodelist[i] != ','; ++i) host += nodelist[i];
  }
  if (host.empty()) throw Error("SLURM node list: expected a host, found '" + nodelist + "'");
  return host;
}

struct Distributed::Group {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
};

Distributed::Distributed() = default;

Distributed::Distributed(const DistributedEnvironment& environment)
    : rank_(environment.rank), size_(environment.size) {
  if (size_ == 1) return;
  const std::string where = "distributed: rank " + std::to_string(rank_) + " of " +
                            std::to_string(size_) + " at " + environment.master_addr + ":" +
                            std::to_string(environment.master_port);
  const auto timeout =
      std::chrono::milliseconds(static_cast<int64_t>(1000 * environment.timeout_s));
  group_ = std::make_unique<Group>();
  try {
    c10d::TCPStoreOptions store;
    store.port = static_cast<uint16_t>(environment.master_port);
    store.isServer = rank_ == 0 && !environment.agent_store;
    store.numWorkers = size_;
    store.waitWorkers = true;
    store.timeout = timeout;
    group_->store = c10::make_intrusive<c10d::TCPStore>(environment.master_addr, store);
    if (!environment.store_prefix.empty())
      group_->store =
          c10::make_intrusive<c10d::PrefixStore>(environment.store_prefix, group_->store);
    auto options = c10d::ProcessGroupGloo::Options::create(timeout);
    if (!environment.interface.empty()) {
      options->devices.push_back(
          c10d::ProcessGroupGloo::createDeviceForInterface(environment.interface));
    } else if (IsLoopback(environment.master_addr)) {
      options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
    } else {
      options->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
    }
    group_->group =
        c10::make_intrusive<c10d::ProcessGroupGloo>(group_->store, rank_, size_, options);
  } catch (const std::exception& e) {
    throw Error(where + ": cannot join the group: " + FirstLine(e.what()));
  }
}

Distributed::~Distributed() = default;

void Distributed::AllReduceSum(const std::vector<at::Tensor>& tensors) const {
  if (size_ == 1 || tensors.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  torch::NoGradGuard no_grad;
  try {
    Flattened(tensors, [&](const torch::Tensor& buffer) {
      std::vector<at::Tensor> one{buffer};
      group_->group->allreduce(one)->wait();
    });
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error("distributed: rank " + std::to_string(rank_) +
                ": all-reduce: " + FirstLine(e.what()));
  }
  seconds_ += SecondsSince(start);
}

void Distributed::AllReduceMean(const std::vector<at::Tensor>& tensors) const {
  for (const at::Tensor& t : tensors)
    if (t.defined() && !t.is_floating_point())
      throw Error("distributed: the mean of an integer tensor");
  AllReduceSum(tensors);
  if (size_ == 1) return;
  torch::NoGradGuard no_grad;
  for (const at::Tensor& t : tensors) t.div_(size_);
}

void Distributed::Broadcast(const std::vector<at::Tensor>& tensors, int root) const {
  if (root < 0 || root >= size_) throw Error("distributed: broadcast from a rank out of range");
  if (size_ == 1 || tensors.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  torch::NoGradGuard no_grad;
  try {
    Flattened(tensors, [&](const torch::Tensor& buffer) {
      std::vector<at::Tensor> one{buffer};
      c10d::BroadcastOptions options;
      options.rootRank = root;
      group_->group->broadcast(one, options)->wait();
    });
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error("distributed: rank " + std::to_string(rank_) +
                ": broadcast: " + FirstLine(e.what()));
  }
  seconds_ += SecondsSince(start);
}

void Distributed::AllReduceSum(std::vector<double>* values) const {
  if (size_ == 1 || values->empty()) return;
  const torch::Tensor t =
      torch::from_blob(values->data(), {static_cast<int64_t>(values->size())}, torch::kDouble);
  AllReduceSum(std::vector<at::Tensor>{t});
}

void Distributed::Barrier() const {
  if (size_ == 1) return;
  const auto start = std::chrono::steady_clock::now();
  try {
    group_->group->barrier()->wait();
  } catch (const std::exception& e) {
    throw Error("distributed: rank " + std::to_string(rank_) + ": barrier: " + FirstLine(e.what()));
  }
  seconds_ += SecondsSince(start);
}

}  // namespace deepcap
