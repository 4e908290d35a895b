#include "learn/training_checkpoint.h"

#include <torch/optim/adam.h>
#include <torch/serialize.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "learn/loss_plot.h"

namespace deepcap {

void SaveTrainingCheckpoint(const std::string& path, const torch::nn::Module& model,
                            const torch::optim::Optimizer& optimiser, int iteration,
                            const std::mt19937_64& rng) {
  torch::serialize::OutputArchive archive, weights, state;
  model.save(weights);
  optimiser.save(state);
  archive.write("model", weights);
  archive.write("optimiser", state);
  archive.write("iteration", c10::IValue(static_cast<int64_t>(iteration)));
  std::ostringstream random;
  random << rng;
  archive.write("rng", c10::IValue(random.str()));
  const std::string temporary = TemporaryPathFor(path);
  archive.save_to(temporary);
  RenameFile(temporary, path);
}

int LoadTrainingCheckpoint(const std::string& path, torch::nn::Module& model,
                           torch::optim::Optimizer& optimiser, std::mt19937_64* rng) {
  torch::serialize::InputArchive archive, weights, state;
  archive.load_from(path);
  archive.read("model", weights);
  archive.read("optimiser", state);
  model.load(weights);
  optimiser.load(state);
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
  const std::string temporary = TemporaryPathFor(path);
  archive.save_to(temporary);
  RenameFile(temporary, path);
}

std::vector<std::string> ReadLogRows(const std::string& log_csv, size_t keep) {
  std::vector<std::string> rows;
  std::ifstream in(log_csv);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(line);
  if (!rows.empty()) rows.erase(rows.begin());  // the header
  rows.resize(std::min(rows.size(), keep));
  return rows;
}

void SetAdamLearningRate(torch::optim::Optimizer& optimiser, double lr) {
  for (auto& group : optimiser.param_groups())
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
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
                     const std::vector<std::string>& rows, const std::string& png) {
  WriteFileAtomically(log_csv, [&](std::ostream& out) {
    out << header << "\n";
    for (const std::string& row : rows) out << row << "\n";
  });
  WriteLossPlot(log_csv, png);
}

}  // namespace deepcap
