// A pool of energies, one per worker thread, built once, that evaluates a batch of samples in
// parallel: each worker re-targets its energy to a sample's observations and parameters and
// evaluates cost and gradient (the training consumer's forward and backward). Every sample is
// evaluated from the same state (parameters not given are reset to the rest pose and zero
// deformation), so the results are identical bit for bit to a serial evaluation, whatever the
// thread count and scheduling.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "losses/frame_energy.h"

namespace deepcap {

struct EnergySample {
  const FrameObservations* observations = nullptr;
  // Parameter values (FrameParameters' sizes); null: the rest DOFs, t = 0, A = T = 0.
  const double* dofs = nullptr;
  const double* translation = nullptr;
  const double* node_euler = nullptr;
  const double* node_translation = nullptr;
};

struct BatchEvaluation {
  Eigen::VectorXd costs;            // per sample
  Eigen::MatrixXd gradients;        // sample-major: row s is sample s's gradient over the groups
  Eigen::MatrixXd term_costs;       // samples x terms
  std::vector<std::string> errors;  // per sample; empty when it evaluated
  bool ok() const;
};

class EnergyPool {
 public:
  using Factory = std::function<std::unique_ptr<FrameEnergy>()>;
  // Builds `num_threads` energies with `factory` (num_threads >= 1; the calling thread is one).
  EnergyPool(const Factory& factory, int num_threads);
  ~EnergyPool();
  EnergyPool(const EnergyPool&) = delete;
  EnergyPool& operator=(const EnergyPool&) = delete;

  int NumThreads() const { return static_cast<int>(energies_.size()); }
  FrameEnergy& energy(int i) { return *energies_[i]; }

  // Evaluates every sample; gradients over `groups` (none when groups is 0).
  void Evaluate(const std::vector<EnergySample>& samples, unsigned groups, BatchEvaluation* out);

 private:
  void Work(int worker);
  void EvaluateSample(int worker, int s);

  std::vector<std::unique_ptr<FrameEnergy>> energies_;
  std::vector<Eigen::VectorXd> gradients_;  // per worker
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  int generation_ = 0, busy_ = 0;
  bool stop_ = false;
  // The current batch.
  const std::vector<EnergySample>* samples_ = nullptr;
  unsigned groups_ = 0;
  BatchEvaluation* out_ = nullptr;
  std::atomic<int> next_{0};
};

}  // namespace deepcap
