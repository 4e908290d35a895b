// Data-parallel training. In one process: two ranks (threads on the loopback) with shares of a
// batch (three samples and one) take rank 0's weights and compute the gradients of the whole
// batch. As `deepcap train` processes started with torchrun's variables on this machine: PoseNet
// and DefNet trained by two processes with batch B end with the parameters of one process
// trained with batch 2B (to float tolerance), and a killed two-process run resumes to the same
// bytes as one never killed.
#include "learn/data_parallel.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <torch/torch.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include "core/text_file.h"
#include "io/json_util.h"
#include "learn/defnet.h"
#include "learn/posenet.h"
#include "learn/training_checkpoint.h"
#include "tiny_posenet_run.h"
#include "two_ranks.h"

extern char** environ;

namespace deepcap {
namespace {

namespace nn = torch::nn;

// A narrow ResNet with a linear head, the shape of PoseNet.
class TinyNetImpl final : public nn::Module {
 public:
  TinyNetImpl() {
    backbone = register_module("backbone", ResNet(ResNetDepth::k18, 4));
    head = register_module("head", nn::Linear(backbone->features(), 3));
  }
  torch::Tensor forward(const torch::Tensor& x) { return head(backbone(x)); }
  ResNet backbone{nullptr};
  nn::Linear head{nullptr};
};
TORCH_MODULE(TinyNet);

// Per-sample costs of a batch of outputs, and their mean: the loss as the bridge makes it.
torch::Tensor Costs(const torch::Tensor& outputs) { return (outputs - 0.5).square().sum(1); }

double MaxDifference(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  EXPECT_EQ(a.size(), b.size());
  double most = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    most = std::max(most,
                    (a[i].to(torch::kDouble) - b[i].to(torch::kDouble)).abs().max().item<double>());
  return most;
}

std::vector<torch::Tensor> Gradients(TinyNet& net) {
  std::vector<torch::Tensor> g;
  for (const torch::Tensor& p : net->parameters()) g.push_back(p.grad().clone());
  return g;
}

// In double precision, so that the sums' order (one batch, or two shares and a collective) is
// far below the tolerance: the gradients are the same function of the samples.
TEST(DataParallel, TwoRanksWithHalfTheBatchTakeTheWholeBatchsGradients) {
  torch::manual_seed(1);
  const torch::Tensor images = torch::randn({4, 3, 32, 32}, torch::kDouble);
  TinyNet whole;
  whole->to(torch::kDouble);
  {
    const torch::Tensor costs = Costs(whole->forward(images));
    costs.mean().backward();
  }
  const std::vector<torch::Tensor> expected = Gradients(whole);
  const double expected_loss = Costs(whole->forward(images)).mean().item<double>();

  testing::RunTwoRanks([&](const Distributed& group) {
    const int r = group.rank();
    torch::manual_seed(10 + r);  // rank 1 starts elsewhere and takes rank 0's weights
    TinyNet net;
    net->to(torch::kDouble);
    if (r == 0) {
      torch::NoGradGuard no_grad;
      for (size_t i = 0; i < net->parameters().size(); ++i)
        net->parameters()[i].copy_(whole->parameters()[i]);
    }
    std::ostringstream report;
    StartDataParallel(group, "RUN", 7, *net, net->backbone, report);
    EXPECT_EQ(report.str().empty(), false);
    std::vector<torch::Tensor> weights;
    for (const torch::Tensor& p : net->parameters()) weights.push_back(p.detach());
    std::vector<torch::Tensor> reference;
    for (const torch::Tensor& p : whole->parameters()) reference.push_back(p.detach());
    EXPECT_EQ(MaxDifference(weights, reference), 0.0);

    // Rank 0 has three of the four samples, rank 1 one (as when the bridge leaves samples out):
    // the gradients are still the whole batch's mean.
    const torch::Tensor mine = r == 0 ? images.narrow(0, 0, 3) : images.narrow(0, 3, 1);
    const torch::Tensor costs = Costs(net->forward(mine));
    StepTotals totals{static_cast<double>(mine.size(0)), costs.sum().item<double>(),
                      Eigen::VectorXd::Constant(1, costs.sum().item<double>())};
    DataParallelBackward(group, &totals, costs.mean(), *net);
    EXPECT_EQ(totals.evaluated, 4);
    EXPECT_NEAR(totals.Loss(), expected_loss, 1e-6 * expected_loss);  // rounded to float
    EXPECT_NEAR(totals.terms[0] / 4, expected_loss, 1e-12 * expected_loss);
    EXPECT_LT(MaxDifference(Gradients(net), expected), 1e-10);
  });
}

TEST(DataParallel, StepTimesNameTheAllReduceOfSeveralProcesses) {
  EXPECT_EQ(StepTimes(0.0125, 0.3, 0.002, 0.04, 1), " (data 12 ms, network 300 ms, bridge 2 ms)");
  EXPECT_EQ(StepTimes(0.0125, 0.3, 0.002, 0.04, 2),
            " (data 12 ms, network 300 ms, bridge 2 ms, all-reduce 40 ms)");
}

// `deepcap train` processes, each with its own variables on top of this environment (less any
// group variables of its own) and its output in a log file.
class Processes {
 public:
  ~Processes() {
    for (pid_t pid : pids_) kill(pid, SIGKILL);
    for (pid_t pid : pids_) waitpid(pid, nullptr, 0);
  }

  void Start(const std::vector<std::string>& args,
             const std::map<std::string, std::string>& variables, const std::string& log) {
    std::vector<std::string> environment;
    for (char** e = environ; *e; ++e) {
      const std::string entry = *e, name = entry.substr(0, entry.find('='));
      if (name != "RANK" && name != "WORLD_SIZE" && name != "LOCAL_WORLD_SIZE" &&
          name != "MASTER_ADDR" && name != "MASTER_PORT" && name != "GLOO_SOCKET_IFNAME" &&
          name.rfind("SLURM_", 0) != 0 && name.rfind("TORCHELASTIC_", 0) != 0)
        environment.push_back(entry);
    }
    for (const auto& [name, value] : variables) environment.push_back(name + "=" + value);
    std::vector<std::string> argv = {DEEPCAP_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> argp, envp;
    for (std::string& a : argv) argp.push_back(a.data());
    for (std::string& e : environment) envp.push_back(e.data());
    argp.push_back(nullptr);
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    pid_t pid = 0;
    const int failed =
        posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, argp.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    ASSERT_EQ(failed, 0) << argv[0];
    pids_.push_back(pid);
    logs_.push_back(log);
  }

  // Waits for every process started, at most `seconds` in all (then kills them); expects each
  // to exit with 0.
  void ExpectAllSucceed(double seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    for (size_t i = 0; i < pids_.size(); ++i) {
      int status = 0;
      while (waitpid(pids_[i], &status, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > deadline) {
          kill(pids_[i], SIGKILL);
          waitpid(pids_[i], &status, 0);
          ADD_FAILURE() << "killed after " << seconds << " s: " << logs_[i] << "\n"
                        << ReadFileToString(logs_[i]);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) continue;
      ADD_FAILURE() << "exit status " << status << ": " << logs_[i] << "\n"
                    << ReadFileToString(logs_[i]);
    }
    pids_.clear();
    logs_.clear();
  }

 private:
  std::vector<pid_t> pids_;
  std::vector<std::string> logs_;
};

std::map<std::string, std::string> Rank(int rank, int port) {
  return {{"RANK", std::to_string(rank)},
          {"WORLD_SIZE", "2"},
          {"MASTER_ADDR", "127.0.0.1"},
          {"MASTER_PORT", std::to_string(port)},
          {"DEEPCAP_DISTRIBUTED_TIMEOUT_S", "60"}};
}

// Starts `args` + --out=DIR/NAME as one process with `--batch=2B`, and as two with `--batch=B`.
void StartOneAndTwo(Processes* processes, const std::vector<std::string>& args, int batch,
                    const std::string& dir, const std::string& one, const std::string& two) {
  std::vector<std::string> single = args;
  single.push_back("--batch=" + std::to_string(2 * batch));
  single.push_back("--out=" + dir + "/" + one);
  processes->Start(single, {}, dir + "/" + one + ".log");
  std::vector<std::string> pair = args;
  pair.push_back("--batch=" + std::to_string(batch));
  pair.push_back("--out=" + dir + "/" + two);
  const int port = testing::FreeLoopbackPort();
  for (int r = 0; r < 2; ++r)
    processes->Start(pair, Rank(r, port), dir + "/" + two + "_rank" + std::to_string(r) + ".log");
}

// A module's parameters, flattened into one vector (double).
torch::Tensor Parameters(const nn::Module& net) {
  std::vector<torch::Tensor> flat;
  for (const torch::Tensor& p : net.parameters()) flat.push_back(p.detach().flatten());
  return torch::cat(flat).to(torch::kDouble);
}

double Rms(const torch::Tensor& t) { return t.square().mean().sqrt().item<double>(); }

// Two runs' networks agree to float tolerance: the batch norms' running statistics (float sums
// in another order) within 1e-5 relative, the parameters within 1e-5 but for a few Adam
// coordinates whose gradient is at rounding level (Adam steps by about lr whatever the
// gradient's size, so rounding can turn one coordinate's step around), and overall a hundredth
// of what training moved them (`moved`: the RMS of the changes). Without the all-reduce the two
// differ by about as much as training moved them.
void ExpectSameNetworks(const nn::Module& one, const nn::Module& two, double moved) {
  EXPECT_GT(moved, 1e-4);
  const torch::Tensor difference = (Parameters(one) - Parameters(two)).abs();
  const double beyond = (difference > 1e-5).sum().item<double>() / difference.numel();
  EXPECT_LT(beyond, 1e-3) << "of " << difference.numel() << " parameters";
  EXPECT_LT(Rms(difference), 1e-2 * moved) << "max " << difference.max().item<double>();
  const auto buffers = two.named_buffers();
  for (const auto& b : one.named_buffers()) {
    const torch::Tensor a = b.value().to(torch::kDouble), c = buffers[b.key()].to(torch::kDouble);
    EXPECT_LE((a - c).abs().max().item<double>(),
              1e-5 * std::max(1.0, a.abs().max().item<double>()))
        << b.key();
  }
}

std::vector<std::vector<double>> LogValues(const std::string& csv) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(ReadFileToString(csv));
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// The losses of two logs agree to float tolerance, row by row.
void ExpectSameLosses(const std::string& a, const std::string& b) {
  const auto x = LogValues(a), y = LogValues(b);
  ASSERT_EQ(x.size(), y.size());
  ASSERT_FALSE(x.empty());
  for (size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(x[i].size(), y[i].size());
    for (size_t j = 0; j < x[i].size(); ++j)
      EXPECT_NEAR(x[i][j], y[i][j], 1e-5 * std::abs(x[i][j]) + 1e-9) << a << " row " << i;
  }
}

TEST(PoseNetDistributed, TwoProcessesEqualOneWithCombinedBatch) {
  if (!std::filesystem::exists(testing::DdcPath("ddc.character")))
    GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const std::string dir = testing::TempDir("posenet_distributed");
  const std::string dataset = testing::SynthesizeSmallDdcSequence(dir, 3, 2.0);
  const std::vector<std::string> args = {
      "train",      "--net=posenet",  "--dataset=" + dataset,     "--width=4",
      "--input=32", "--iterations=3", "--checkpoint_every=2",     "--lr=1e-3",
      "--seed=5",   "--threads=1",    "--landmark_schedule=0,1,2"};
  {
    Processes processes;
    StartOneAndTwo(&processes, args, 2, dir, "one", "two");
    processes.ExpectAllSucceed(50);
  }
  // The parameters and batch-norm statistics of batch 4 in one process.
  const nlohmann::json run = ReadJsonFile(dir + "/two/run.json");
  EXPECT_EQ(run["options"]["world_size"], 2);
  EXPECT_FALSE(ReadJsonFile(dir + "/one/run.json")["options"].contains("world_size"));
  // The network the runs started from: the seed's, the head at the mean pose.
  std::vector<double> mean_pose;
  for (int dof : run.at("regressed_dofs")) mean_pose.push_back(run.at("initial_pose")[dof]);
  torch::manual_seed(5);
  PoseNet start(ResNetDepth::k18, 4, mean_pose);
  PoseNet one(ResNetDepth::k18, 4, mean_pose), two(ResNetDepth::k18, 4, mean_pose);
  LoadPoseNetRunWeights(dir + "/one", one);
  LoadPoseNetRunWeights(dir + "/two", two);
  ExpectSameNetworks(*one, *two, Rms(Parameters(*one) - Parameters(*start)));
  ExpectSameLosses(dir + "/one/log.csv", dir + "/two/log.csv");
  // Rank 0 reported and logged the step times with the all-reduce; rank 1 said nothing.
  EXPECT_EQ(ReadFileToString(dir + "/two/timing.csv")
                .rfind("iteration,seconds,data_s,network_s,bridge_s,allreduce_s\n0,", 0),
            0u);
  EXPECT_NE(ReadFileToString(dir + "/two_rank0.log").find("all-reduce"), std::string::npos);
  EXPECT_EQ(ReadFileToString(dir + "/two_rank1.log").find("train: 3/3"), std::string::npos);

  // Two processes killed after iteration 2 (the checkpoint) and started again end with the
  // bytes of the run never killed.
  std::vector<std::string> resumed = args;
  resumed.push_back("--batch=2");
  resumed.push_back("--out=" + dir + "/resumed");
  for (const char* stop : {"--stop_after=2", "--stop_after=-1"}) {
    Processes processes;
    std::vector<std::string> call = resumed;
    call.push_back(stop);
    const int port = testing::FreeLoopbackPort();
    for (int r = 0; r < 2; ++r)
      processes.Start(call, Rank(r, port), dir + "/resumed_rank" + std::to_string(r) + ".log");
    processes.ExpectAllSucceed(40);
  }
  EXPECT_NE(ReadFileToString(dir + "/resumed_rank1.log").find("rank 1 of 2"), std::string::npos);
  EXPECT_NE(ReadFileToString(dir + "/resumed_rank0.log").find("resuming"), std::string::npos);
  for (const char* file : {"posenet.pt", "checkpoint.pt", "log.csv"})
    EXPECT_EQ(ReadFileToString(dir + "/resumed/" + file), ReadFileToString(dir + "/two/" + file))
        << file;
}

TEST(DefNetDistributed, TwoProcessesEqualOneWithCombinedBatch) {
  if (!std::filesystem::exists(testing::DdcPath("ddc.character")))
    GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const std::string dir = testing::TempDir("defnet_distributed");
  PoseNetTrainingOptions posenet;
  std::ostringstream progress;
  ASSERT_TRUE(testing::TrainTinyPoseNet(dir, "posenet", 1, progress, &posenet));
  // Coarse masks: at 0.5 the allreduce's float order, amplified by Adam's first steps, moves
  // the third loss by 0.2 %.
  const std::vector<std::string> args = {"train",
                                         "--net=defnet",
                                         "--posenet=" + posenet.out,
                                         "--dataset=" + posenet.dataset,
                                         "--graph_nodes=40",
                                         "--iterations=3",
                                         "--silhouette_cameras=2",
                                         "--silhouette_scale=0.25",
                                         "--lr=1e-3",
                                         "--seed=3",
                                         "--threads=1"};
  {
    Processes processes;
    StartOneAndTwo(&processes, args, 2, dir, "one", "two");
    processes.ExpectAllSucceed(50);
  }
  const int nodes = ReadJsonFile(dir + "/two/run.json").at("num_nodes");
  EXPECT_EQ(ReadJsonFile(dir + "/two/run.json")["options"]["world_size"], 2);
  DefNet one(ResNetDepth::k18, 4, nodes), two(ResNetDepth::k18, 4, nodes);
  LoadRunWeights(dir + "/one", "defnet.pt", *one);
  LoadRunWeights(dir + "/two", "defnet.pt", *two);
  // The network the runs started from: PoseNet's backbone, the head at zero.
  const std::vector<double> mean_pose(
      ReadJsonFile(posenet.out + "/run.json").at("regressed_dofs").size(), 0.0);
  PoseNet trained_posenet(ResNetDepth::k18, 4, mean_pose);
  LoadPoseNetRunWeights(posenet.out, trained_posenet);
  DefNet start(ResNetDepth::k18, 4, nodes);
  {
    torch::NoGradGuard no_grad;
    const auto from = trained_posenet->backbone()->named_parameters();
    for (auto& p : start->backbone()->named_parameters()) p.value().copy_(from[p.key()]);
  }
  ExpectSameNetworks(*one, *two, Rms(Parameters(*one) - Parameters(*start)));
  ExpectSameLosses(dir + "/one/log.csv", dir + "/two/log.csv");
  EXPECT_NE(ReadFileToString(dir + "/two/timing.csv").find(",bridge_s,allreduce_s\n"),
            std::string::npos);
}

}  // namespace
}  // namespace deepcap
