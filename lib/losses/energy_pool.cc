#include "losses/energy_pool.h"

#include <algorithm>

#include "core/error.h"

namespace deepcap {

bool BatchEvaluation::ok() const {
  return std::all_of(errors.begin(), errors.end(), [](const std::string& e) { return e.empty(); });
}

EnergyPool::EnergyPool(const Factory& factory, int num_threads) {
  if (num_threads < 1) throw Error("EnergyPool: expected at least one thread");
  for (int i = 0; i < num_threads; ++i) energies_.push_back(factory());
  gradients_.resize(num_threads);
  for (int i = 1; i < num_threads; ++i) threads_.emplace_back([this, i] { Work(i); });
}

EnergyPool::~EnergyPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void EnergyPool::EvaluateSample(int worker, int s) {
  const EnergySample& sample = (*samples_)[s];
  FrameEnergy& energy = *energies_[worker];
  FrameParameters& p = energy.parameters();
  const Character& character = energy.state().character();
  if (sample.dofs) {
    std::copy(sample.dofs, sample.dofs + p.NumDofs(), p.dofs_block());
  } else {
    p.dofs() = character.rest_dofs;
  }
  if (sample.translation) {
    p.translation() = Eigen::Map<const Eigen::Vector3d>(sample.translation);
  } else {
    p.translation().setZero();
  }
  if (sample.node_euler) {
    p.node_euler() = Eigen::Map<const Eigen::VectorXd>(sample.node_euler, 3 * p.NumNodes());
  } else {
    p.node_euler().setZero();
  }
  if (sample.node_translation) {
    p.node_translation() =
        Eigen::Map<const Eigen::VectorXd>(sample.node_translation, 3 * p.NumNodes());
  } else {
    p.node_translation().setZero();
  }
  std::string& error = out_->errors[s];
  error.clear();
  double cost = 0;
  Eigen::VectorXd* gradient = groups_ ? &gradients_[worker] : nullptr;
  try {
    if (!sample.observations) throw Error("EnergyPool: sample without observations");
    energy.SetObservations(*sample.observations);
    if (!energy.TryEvaluate(groups_, &cost, gradient, &error)) cost = 0;
  } catch (const std::exception& e) {
    error = e.what();
  }
  out_->costs[s] = error.empty() ? cost : 0.0;
  if (gradient) {
    if (error.empty()) {
      out_->gradients.row(s) = gradient->transpose();
    } else {
      out_->gradients.row(s).setZero();
    }
  }
  for (int t = 0; t < energy.NumTerms(); ++t)
    out_->term_costs(s, t) = error.empty() ? energy.LastTermCost(t) : 0.0;
}

void EnergyPool::Work(int worker) {
  int seen = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    for (int s; (s = next_.fetch_add(1)) < static_cast<int>(samples_->size());)
      EvaluateSample(worker, s);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    done_.notify_all();
  }
}

void EnergyPool::Evaluate(const std::vector<EnergySample>& samples, unsigned groups,
                          BatchEvaluation* out) {
  const int n = static_cast<int>(samples.size());
  const FrameParameters& p = energies_[0]->parameters();
  const int size = groups ? p.GroupsSize(groups) : 0;
  if (out->costs.size() != n) out->costs.resize(n);
  if (out->gradients.rows() != n || out->gradients.cols() != size) out->gradients.resize(n, size);
  if (out->term_costs.rows() != n || out->term_costs.cols() != energies_[0]->NumTerms())
    out->term_costs.resize(n, energies_[0]->NumTerms());
  out->errors.resize(n);
  samples_ = &samples;
  groups_ = groups;
  out_ = out;
  next_ = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    busy_ = static_cast<int>(threads_.size());
    ++generation_;
  }
  start_.notify_all();
  for (int s; (s = next_.fetch_add(1)) < n;) EvaluateSample(0, s);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_ == 0; });
}

}  // namespace deepcap
