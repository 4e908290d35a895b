// What every training run (PoseNet, DefNet, their adaptations) keeps in its folder besides the
// model: the checkpoint (model, optimiser, iteration and the sampler's random state, written
// atomically) and the per-iteration log (log.csv with its loss curve loss.png, timing.csv), so a
// killed run resumes exactly where its last checkpoint left it. The log is written before the
// checkpoint: a kill between them leaves a log ahead of the checkpoint, which the resumed run
// cuts back to the checkpoint's iteration (the other order would lose the rows in between).
#pragma once

#include <torch/nn/module.h>
#include <torch/optim/optimizer.h>

#include <ostream>
#include <random>
#include <string>
#include <vector>

namespace deepcap {

// Writes `path` atomically.
void SaveTrainingCheckpoint(const std::string& path, const torch::nn::Module& model,
                            const torch::optim::Optimizer& optimiser, int iteration,
                            const std::mt19937_64& rng);
// Loads `path` into the model, the optimiser and rng; returns the iteration it was saved at.
int LoadTrainingCheckpoint(const std::string& path, torch::nn::Module& model,
                           torch::optim::Optimizer& optimiser, std::mt19937_64* rng);

// Loads a run's trained weights into `model`: RUN/final_name, or, while the run is still
// training, the model of RUN/checkpoint.pt. Returns the checkpoint's iteration, or -1 for the
// final model; throws Error naming the run without either.
int LoadRunWeights(const std::string& run_dir, const std::string& final_name,
                   torch::nn::Module& model);
// Saves the final model atomically (CPU tensors).
void SaveFinalModel(const std::string& path, const torch::nn::Module& model);

// The rows of a run's log.csv (header left out), the first `keep` of them, each followed by its
// timing columns from timing.csv beside it when that file has the row.
std::vector<std::string> ReadLogRows(const std::string& log_csv, size_t keep);
// Sets every parameter group's Adam learning rate.
// Every parameter group's rate: lr, times group_scale[g] for the groups it names.
void SetAdamLearningRate(torch::optim::Optimizer& optimiser, double lr,
                         const std::vector<double>& group_scale = {});
// Reports samples the bridge left out of an iteration ("N samples left out, e.g. <error>") to
// `progress`; returns how many there were.
int ReportFailedSamples(const std::vector<std::string>& errors, int iteration,
                        std::ostream& progress);
// Writes the per-iteration log, each file atomically: timing.csv beside `log_csv` (the
// iteration and the last `timing_columns` columns of `header` and `rows`: wall-clock times,
// different in every run), `log_csv` (the header and rows without them: what the run computes,
// the same bytes whether or not it was killed and resumed), then its loss curve into `png`.
void WriteLogAndPlot(const std::string& log_csv, const std::string& header,
                     const std::vector<std::string>& rows, const std::string& png,
                     int timing_columns = 0);

}  // namespace deepcap
