// The data-parallel group: its rendezvous from torchrun's and SLURM's variables, and its
// collectives between two ranks on the loopback (two threads, each its own Gloo group member).
#include "learn/distributed.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <map>
#include <string>

#include "core/error.h"
#include "two_ranks.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

DistributedEnvironment Read(const std::map<std::string, std::string>& variables) {
  return ReadDistributedEnvironment([&](const char* name) -> const char* {
    const auto found = variables.find(name);
    return found == variables.end() ? nullptr : found->second.c_str();
  });
}

TEST(DistributedEnvironment, ReadsTorchrunAndSlurmVariables) {
  // None: one process, all cores.
  DistributedEnvironment e = Read({});
  EXPECT_EQ(e.rank, 0);
  EXPECT_EQ(e.size, 1);
  EXPECT_EQ(e.threads, 0);
  EXPECT_EQ(e.source, "");

  // torchrun: its variables, LOCAL_WORLD_SIZE processes sharing the machine's cores.
  e = Read({{"RANK", "3"},
            {"WORLD_SIZE", "8"},
            {"MASTER_ADDR", "node07"},
            {"MASTER_PORT", "29400"},
            {"LOCAL_WORLD_SIZE", "4"},
            {"GLOO_SOCKET_IFNAME", "ib0"},
            {"DEEPCAP_DISTRIBUTED_TIMEOUT_S", "90"}});
  EXPECT_EQ(e.rank, 3);
  EXPECT_EQ(e.size, 8);
  EXPECT_EQ(e.master_addr, "node07");
  EXPECT_EQ(e.master_port, 29400);
  EXPECT_EQ(e.interface, "ib0");
  EXPECT_EQ(e.timeout_s, 90);
  EXPECT_EQ(e.source, "RANK/WORLD_SIZE");
  EXPECT_FALSE(e.agent_store);
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  EXPECT_EQ(e.threads, std::max(1, cores / 4));

  // srun: SLURM's, the master the first host of the job's nodes, its CPUs per task; RANK wins
  // where both are set.
  e = Read({{"SLURM_PROCID", "5"},
            {"SLURM_NTASKS", "6"},
            {"SLURM_JOB_NODELIST", "gpu[012-014,20],cpu1"},
            {"SLURM_CPUS_PER_TASK", "7"}});
  EXPECT_EQ(e.rank, 5);
  EXPECT_EQ(e.size, 6);
  EXPECT_EQ(e.master_addr, "gpu012");
  EXPECT_EQ(e.master_port, 29500);
  EXPECT_EQ(e.threads, 7);
  EXPECT_EQ(e.source, "SLURM_PROCID/SLURM_NTASKS");
  e = Read({{"SLURM_PROCID", "5"}, {"SLURM_NTASKS", "6"}, {"RANK", "1"}, {"WORLD_SIZE", "2"}});
  EXPECT_EQ(e.rank, 1);
  EXPECT_EQ(e.size, 2);
  EXPECT_EQ(e.master_addr, "127.0.0.1");
  EXPECT_EQ(e.threads, std::max(1, cores / 2));  // both on the loopback: this machine
  // Under torchrun's static rendezvous its agent serves the store: every rank is a client, the
  // keys prefixed per restart.
  e = Read({{"RANK", "0"},
            {"WORLD_SIZE", "2"},
            {"TORCHELASTIC_USE_AGENT_STORE", "True"},
            {"TORCHELASTIC_RESTART_COUNT", "1"}});
  EXPECT_TRUE(e.agent_store);
  EXPECT_EQ(e.store_prefix, "deepcap/1/");
  // A job of one task is one process.
  EXPECT_EQ(Read({{"SLURM_PROCID", "0"}, {"SLURM_NTASKS", "1"}}).size, 1);

  EXPECT_EQ(FirstSlurmHost("node1"), "node1");
  EXPECT_EQ(FirstSlurmHost("a,b"), "a");
  EXPECT_EQ(FirstSlurmHost("n[3,5-9]"), "n3");
  EXPECT_EQ(FirstSlurmHost("n[08-09]-ib,m1"), "n08-ib");

  EXPECT_THAT(
      [] {
        Read({{"RANK", "1"}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("RANK, WORLD_SIZE: expected both")));
  EXPECT_THAT(
      [] {
        Read({{"RANK", "2"}, {"WORLD_SIZE", "2"}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("expected a rank in [0, 2)")));
  EXPECT_THAT(
      [] {
        Read({{"RANK", "x"}, {"WORLD_SIZE", "2"}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("RANK: expected a number, found 'x'")));
  EXPECT_THAT(
      [] {
        Read({{"RANK", "0"}, {"WORLD_SIZE", "2"}, {"MASTER_PORT", "70000"}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("MASTER_PORT: expected a port")));
  EXPECT_THROW(Read({{"DEEPCAP_DISTRIBUTED_TIMEOUT_S", "-1"}}), Error);
}

TEST(Distributed, OneProcessCollectivesLeaveTheValues) {
  const Distributed one;
  EXPECT_EQ(one.rank(), 0);
  EXPECT_EQ(one.size(), 1);
  EXPECT_TRUE(one.main());
  const torch::Tensor t = torch::arange(4, torch::kFloat);
  one.AllReduceMean({t});
  one.Broadcast({t});
  one.Barrier();
  EXPECT_TRUE(t.equal(torch::arange(4, torch::kFloat)));
  std::vector<double> values = {1.5, 2};
  one.AllReduceSum(&values);
  EXPECT_EQ(values, (std::vector<double>{1.5, 2}));
  EXPECT_EQ(one.CollectiveSeconds(), 0);
}

TEST(Distributed, TwoRanksSumAverageBroadcastAndWait) {
  testing::RunTwoRanks([](const Distributed& group) {
    const int r = group.rank();
    EXPECT_EQ(group.size(), 2);
    EXPECT_EQ(group.main(), r == 0);
    // Tensors of several shapes and dtypes at once (flattened per dtype), non-contiguous ones
    // too.
    const torch::Tensor a = torch::full({2, 3}, 1.0 + r, torch::kFloat);
    const torch::Tensor b = torch::full({4}, 10.0 * (r + 1), torch::kDouble);
    const torch::Tensor c = torch::arange(6, torch::kFloat).view({2, 3}).t().contiguous() * (r + 1);
    const torch::Tensor strided = torch::zeros({3, 4}).t();
    strided.fill_(r == 0 ? 1.0 : 3.0);
    group.AllReduceSum({a, b, c, strided});
    EXPECT_TRUE(a.equal(torch::full({2, 3}, 3.0, torch::kFloat)));
    EXPECT_TRUE(b.equal(torch::full({4}, 30.0, torch::kDouble)));
    EXPECT_TRUE(c.equal(torch::arange(6, torch::kFloat).view({2, 3}).t() * 3));
    EXPECT_TRUE(strided.equal(torch::full({4, 3}, 4.0)));
    const torch::Tensor mean = torch::full({5}, r == 0 ? 2.0 : 4.0);
    group.AllReduceMean({mean});
    EXPECT_TRUE(mean.equal(torch::full({5}, 3.0)));
    EXPECT_THROW(group.AllReduceMean({torch::zeros({1}, torch::kLong)}), Error);
    std::vector<double> values = {r + 0.5, 1.0};
    group.AllReduceSum(&values);
    EXPECT_EQ(values, (std::vector<double>{2.0, 2.0}));
    // Rank 1's values to both, parameters that need gradients among them.
    const torch::Tensor weight = torch::full({3}, r + 7.0).requires_grad_();
    const torch::Tensor count = torch::full({1}, r + 1, torch::kLong);
    group.Broadcast({weight, count}, /*root=*/1);
    EXPECT_TRUE(weight.equal(torch::full({3}, 8.0)));
    EXPECT_EQ(count.item<int64_t>(), 2);
    group.Barrier();
    EXPECT_GT(group.CollectiveSeconds(), 0);
  });
}

TEST(Distributed, TwoRanksMeetAtTheStoreOfTorchrunsAgent) {
  // The agent's store, already served on the port; both ranks connect to it as clients.
  c10d::TCPStoreOptions options;
  options.port = static_cast<uint16_t>(testing::FreeLoopbackPort());
  options.isServer = true;
  options.waitWorkers = false;
  options.timeout = std::chrono::seconds(30);
  const auto agent = c10::make_intrusive<c10d::TCPStore>("127.0.0.1", options);
  std::thread ranks[2];
  double sums[2] = {0, 0};
  for (int r = 0; r < 2; ++r) {
    ranks[r] = std::thread([&, r] {
      DistributedEnvironment environment;
      environment.rank = r;
      environment.size = 2;
      environment.master_port = options.port;
      environment.agent_store = true;
      environment.store_prefix = "deepcap/0/";
      environment.timeout_s = 30;
      try {
        const Distributed group(environment);
        std::vector<double> value = {r + 1.0};
        group.AllReduceSum(&value);
        sums[r] = value[0];
      } catch (const std::exception& e) {
        ADD_FAILURE() << "rank " << r << ": " << e.what();
      }
    });
  }
  for (std::thread& t : ranks) t.join();
  EXPECT_EQ(sums[0], 3);
  EXPECT_EQ(sums[1], 3);
}

TEST(Distributed, AProcessThatCannotJoinSaysWhere) {
  DistributedEnvironment environment;
  environment.rank = 1;  // no rank 0 serves the store
  environment.size = 2;
  environment.master_port = testing::FreeLoopbackPort();
  environment.timeout_s = 1;
  EXPECT_THAT([&] { Distributed group(environment); },
              ::testing::ThrowsMessage<Error>(HasSubstr("distributed: rank 1 of 2 at 127.0.0.1:")));
}

}  // namespace
}  // namespace deepcap
