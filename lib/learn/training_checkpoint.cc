#include "learn/training_checkpoint.h"

#include <torch/optim/adam.h>
#include <torch/serialize.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "core/atomic_file.h"
#include "core/error.h"
#include "learn/loss_plot.h"

namespace deepcap {
namespace {

// Into memory, then by WriteStringAtomically. Not save_to(file name): the zip inside names its
// records after the file it is written to, and the temporary name holds the process id, so the
// same model saved by another process (a resumed run) differed. Nor save_to(file stream): when a
// write fails (a full disk) torch's zip writer throws again from its destructor, which aborts.
void SaveArchive(const std::string& path, torch::serialize::OutputArchive& archive) {
  std::ostringstream bytes;
  archive.save_to(bytes);
  WriteStringAtomically(path, bytes.str());
}

std::string TimingPathFor(const std::string& log_csv) {
  return (std::filesystem::path(log_csv).parent_path() / "timing.csv").string();
}

std::vector<std::string> ReadRows(const std::string& csv) {
  std::vector<std::string> rows;
  std::ifstream in(csv);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(line);
  if (!rows.empty()) rows.erase(rows.begin());  // the header
  return rows;
}

// `row` cut after its first `columns` comma-separated cells: {those, the rest}.
// (`columns` >= 1).
std::pair<std::string, std::string> SplitColumns(const std::string& row, int columns) {
  size_t at = std::string::npos;
  for (int c = 0; c < columns; ++c) {
    at = row.find(',', at == std::string::npos ? 0 : at + 1);
    if (at == std::string::npos) return {row, ""};
  }
  return {row.substr(0, at), row.substr(at + 1)};
}

// Adam's state by parameter position ("adam/<group>/<index>/..."). Optimizer::save keys it by
// the parameters' addresses, which differ in every process: the checkpoint of a resumed run
// differed byte for byte from an uninterrupted run's though every value was the same.
std::string AdamKey(size_t group, size_t index) {
  return "adam/" + std::to_string(group) + "/" + std::to_string(index);
}

void SaveOptimiserState(const torch::optim::Optimizer& optimiser,
                        torch::serialize::OutputArchive& archive) {
  if (!dynamic_cast<const torch::optim::Adam*>(&optimiser)) {
    torch::serialize::OutputArchive state;
    optimiser.save(state);
    archive.write("optimiser", state);
    return;
  }
  const auto& groups = optimiser.param_groups();
  for (size_t g = 0; g < groups.size(); ++g) {
    const std::vector<torch::Tensor>& params = groups[g].params();
    for (size_t i = 0; i < params.size(); ++i) {
      const auto found =
          optimiser.state().find(c10::guts::to_string(params[i].unsafeGetTensorImpl()));
      if (found == optimiser.state().end()) continue;  // not stepped yet
      const auto& s = static_cast<const torch::optim::AdamParamState&>(*found->second);
      const std::string key = AdamKey(g, i);
      archive.write(key + "/step", c10::IValue(s.step()));
      archive.write(key + "/exp_avg", s.exp_avg(), /*is_buffer=*/true);
      archive.write(key + "/exp_avg_sq", s.exp_avg_sq(), /*is_buffer=*/true);
      if (s.max_exp_avg_sq().defined())
        archive.write(key + "/max_exp_avg_sq", s.max_exp_avg_sq(), /*is_buffer=*/true);
    }
  }
}

void LoadOptimiserState(torch::serialize::InputArchive& archive,
                        torch::optim::Optimizer& optimiser) {
  torch::serialize::InputArchive state;
  if (archive.try_read("optimiser", state)) {  // a checkpoint made before the state by position
    optimiser.load(state);
    return;
  }
  auto& groups = optimiser.param_groups();
  for (size_t g = 0; g < groups.size(); ++g) {
    const std::vector<torch::Tensor>& params = groups[g].params();
    for (size_t i = 0; i < params.size(); ++i) {
      const std::string key = AdamKey(g, i);
      c10::IValue step;
      if (!archive.try_read(key + "/step", step)) continue;
      auto s = std::make_unique<torch::optim::AdamParamState>();
      s->step(step.toInt());
      torch::Tensor exp_avg, exp_avg_sq, max_exp_avg_sq;
      archive.read(key + "/exp_avg", exp_avg, /*is_buffer=*/true);
      archive.read(key + "/exp_avg_sq", exp_avg_sq, /*is_buffer=*/true);
      s->exp_avg(exp_avg.to(params[i].device()));
      s->exp_avg_sq(exp_avg_sq.to(params[i].device()));
      if (archive.try_read(key + "/max_exp_avg_sq", max_exp_avg_sq, /*is_buffer=*/true))
        s->max_exp_avg_sq(max_exp_avg_sq.to(params[i].device()));
      optimiser.state()[c10::guts::to_string(params[i].unsafeGetTensorImpl())] = std::move(s);
    }
  }
}

}  // namespace

void SaveTrainingCheckpoint(const std::string& path, const torch::nn::Module& model,
                            const torch::optim::Optimizer& optimiser, int iteration,
                            const std::mt19937_64& rng) {
  torch::serialize::OutputArchive archive, weights;
  model.save(weights);
  archive.write("model", weights);
  SaveOptimiserState(optimiser, archive);
  archive.write("iteration", c10::IValue(static_cast<int64_t>(iteration)));
  std::ostringstream random;
  random << rng;
  archive.write("rng", c10::IValue(random.str()));
  SaveArchive(path, archive);
}

int LoadTrainingCheckpoint(const std::string& path, torch::nn::Module& model,
                           torch::optim::Optimizer& optimiser, std::mt19937_64* rng) {
  torch::serialize::InputArchive archive, weights;
  archive.load_from(path);
  archive.read("model", weights);
  model.load(weights);
  LoadOptimiserState(archive, optimiser);
  c10::IValue iteration, random;
  archive.read("iteration", iteration);
  archive.read("rng", random);
  std::istringstream(random.toStringRef()) >> *rng;
  return static_cast<int>(iteration.toInt());
}

int LoadRunWeights(const std::string& run_dir, const std::string& final_name,
                   torch::nn::Module& model) {
  const std::string final_model = run_dir + "/" + final_name;
  const std::string checkpoint = run_dir + "/checkpoint.pt";
  torch::serialize::InputArchive archive;
  if (std::filesystem::exists(final_model)) {
    archive.load_from(final_model);
    model.load(archive);
    return -1;
  }
  if (!std::filesystem::exists(checkpoint))
    throw Error(run_dir + ": expected " + final_name + " or checkpoint.pt (a trained run)");
  archive.load_from(checkpoint);
  torch::serialize::InputArchive weights;
  archive.read("model", weights);
  model.load(weights);
  c10::IValue iteration;
  archive.read("iteration", iteration);
  return static_cast<int>(iteration.toInt());
}

void SaveFinalModel(const std::string& path, const torch::nn::Module& model) {
  torch::serialize::OutputArchive archive;
  model.save(archive);
  SaveArchive(path, archive);
}

std::vector<std::string> ReadLogRows(const std::string& log_csv, size_t keep) {
  std::vector<std::string> rows = ReadRows(log_csv);
  rows.resize(std::min(rows.size(), keep));
  // The timing columns of the same iterations, where timing.csv has them.
  const std::vector<std::string> timing = ReadRows(TimingPathFor(log_csv));
  for (size_t i = 0; i < rows.size() && i < timing.size(); ++i) {
    const auto [iteration, seconds] = SplitColumns(timing[i], 1);
    if (iteration == SplitColumns(rows[i], 1).first && !seconds.empty()) rows[i] += "," + seconds;
  }
  return rows;
}

void SetAdamLearningRate(torch::optim::Optimizer& optimiser, double lr,
                         const std::vector<double>& group_scale) {
  auto& groups = optimiser.param_groups();
  for (size_t g = 0; g < groups.size(); ++g)
    static_cast<torch::optim::AdamOptions&>(groups[g].options())
        .lr(lr * (g < group_scale.size() ? group_scale[g] : 1.0));
}

int ReportFailedSamples(const std::vector<std::string>& errors, int iteration,
                        std::ostream& progress) {
  int failed = 0;
  for (const std::string& error : errors) failed += !error.empty();
  if (failed > 0)
    progress << "train: iteration " << iteration << ": " << failed << " samples left out, e.g. "
             << *std::find_if(errors.begin(), errors.end(),
                              [](const std::string& e) { return !e.empty(); })
             << "\n";
  return failed;
}

void WriteLogAndPlot(const std::string& log_csv, const std::string& header,
                     const std::vector<std::string>& rows, const std::string& png,
                     int timing_columns) {
  const int columns = static_cast<int>(std::count(header.begin(), header.end(), ',')) + 1;
  const int kept = std::max(1, columns - std::max(0, timing_columns));
  if (kept < columns) {
    WriteFileAtomically(TimingPathFor(log_csv), [&](std::ostream& out) {
      const auto [head, timing_head] = SplitColumns(header, kept);
      out << SplitColumns(head, 1).first << "," << timing_head << "\n";
      for (const std::string& row : rows) {
        const auto [cells, timing] = SplitColumns(row, kept);
        if (!timing.empty()) out << SplitColumns(cells, 1).first << "," << timing << "\n";
      }
    });
  }
  WriteFileAtomically(log_csv, [&](std::ostream& out) {
    out << SplitColumns(header, kept).first << "\n";
    for (const std::string& row : rows) out << SplitColumns(row, kept).first << "\n";
  });
  WriteLossPlot(log_csv, png);
}

}  // namespace deepcap
