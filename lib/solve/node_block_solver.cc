#include "solve/node_block_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/stopwatch.h"
#include "solve/levenberg_marquardt.h"

namespace deepcap {
namespace {

constexpr int kNodeSize = 6;  // A_k (3), T_k (3)
using Block6 = Eigen::Matrix<double, kNodeSize, kNodeSize>;

}  // namespace

class NodeBlockSolver::Impl final : public FrameEnergy::BlockVisitor,
                                    public LevenbergMarquardtProblem {
 public:
  Impl(FrameEnergy* energy, const NodeBlockSolverOptions& options)
      : energy_(*energy), options_(options), num_nodes_(energy->parameters().NumNodes()) {
    if (num_nodes_ == 0) throw Error("node block solver: the energy has no graph");
    BuildPattern();
  }

  NodeBlockSolverSummary Solve(double initial_radius);
  double EvaluateNormalEquations() {
    double cost = 0;
    std::string error;
    if (!EvaluateJacobians(true, &cost, &error)) throw Error(error);
    return cost;
  }
  const Eigen::VectorXd& gradient() const { return g_; }
  Eigen::VectorXd MultiplyNormal(const Eigen::VectorXd& x) const {
    Eigen::VectorXd y(x.size());
    Multiply(x, false, &y);
    return y;
  }
  void Visit(const FrameEnergy::BlockJacobian& block) override;

  // LevenbergMarquardtProblem.
  bool Linearize(bool new_point, double* cost, std::string* error) override {
    return EvaluateJacobians(new_point, cost, error);
  }
  bool EvaluateCost(double* cost, std::string* error) override {
    return energy_.TryEvaluateBlocks(0, true, cost, nullptr, error);
  }
  bool SolveDamped(const Eigen::VectorXd& damping, Eigen::VectorXd* delta,
                   int* inner_iterations) override {
    damping_ = damping;
    return options_.linear_solver == NodeBlockLinearSolver::kCholesky
               ? SolveCholesky(delta)
               : SolveConjugateGradients(delta, inner_iterations);
  }
  Eigen::VectorXd Diagonal() const override {
    Eigen::VectorXd diagonal(kNodeSize * num_nodes_);
    for (int k = 0; k < num_nodes_; ++k)
      diagonal.segment<kNodeSize>(kNodeSize * k) = h_[diagonal_pair_[k]].diagonal();
    return diagonal;
  }
  const Eigen::VectorXd& Gradient() const override { return g_; }
  void Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const override {
    Multiply(x, false, y);
  }
  double ParameterNorm() const override;
  void Move(const Eigen::VectorXd& delta, double sign) override;

 private:
  void BuildPattern();
  bool EvaluateJacobians(bool new_point, double* cost, std::string* error);
  // y = H x (+ the damping when `damped`).
  void Multiply(const Eigen::VectorXd& x, bool damped, Eigen::VectorXd* y) const;
  bool SolveCholesky(Eigen::VectorXd* delta);
  bool SolveConjugateGradients(Eigen::VectorXd* delta, int* iterations);

  FrameEnergy& energy_;
  const NodeBlockSolverOptions options_;
  const int num_nodes_;
  // Per residual block: per parameter block, its local node (an index into the block's nodes)
  // and slot (0: A_k, 3: T_k), or -1 outside the nodes; its nodes; and for each pair u <= v of
  // its nodes the upper node pair that holds their product.
  std::vector<int> param_begin_, param_local_, param_slot_;
  std::vector<int> node_begin_, block_nodes_;
  std::vector<int> pair_begin_, pair_of_;
  int max_rows_ = 0, max_nodes_ = 0;
  std::vector<std::pair<int, int>> pairs_;  // upper node pairs (k <= l)
  std::vector<Block6> h_;                   // H_kl per pair
  std::vector<int> diagonal_pair_;          // per node, its (k, k) pair
  Eigen::VectorXd g_;                       // J^T r, node-major (6k + slot)
  Eigen::SparseMatrix<double> damped_;      // upper triangle, fixed pattern
  std::vector<int> value_of_;               // per pair and column of l: its first value
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Upper> cholesky_;
  bool analysed_ = false;
  Eigen::VectorXd damping_;  // per parameter, added to H's diagonal
  std::vector<Eigen::LLT<Block6>> preconditioner_;
  Eigen::VectorXd cg_r_, cg_z_, cg_p_, cg_q_;
  std::vector<double> scratch_;   // a block's active Jacobian rows, 6 columns per node
  std::vector<double> r_active_;  // and their residuals
};

void NodeBlockSolver::Impl::BuildPattern() {
  const int num_blocks = energy_.NumResidualBlocks();
  std::vector<std::pair<int, int>> pairs;
  for (int k = 0; k < num_nodes_; ++k) pairs.emplace_back(k, k);
  for (int b = 0; b < num_blocks; ++b) {
    param_begin_.push_back(static_cast<int>(param_local_.size()));
    node_begin_.push_back(static_cast<int>(block_nodes_.size()));
    const std::vector<ParameterGroup>& groups = energy_.BlockGroups(b);
    const std::vector<int>& indices = energy_.BlockIndices(b);
    const std::vector<int32_t>& sizes = energy_.BlockSizes(b);
    const int first = node_begin_.back();
    for (size_t p = 0; p < groups.size(); ++p) {
      int local = -1, slot = 0;
      if (groups[p] == kNodeEulerGroup || groups[p] == kNodeTranslationGroup) {
        if (sizes[p] != 3 || indices[p] % 3 != 0)
          throw Error("node block solver: a node parameter block that is not one node's");
        const int node = indices[p] / 3;
        const auto nodes_end = block_nodes_.end();
        const auto found = std::find(block_nodes_.begin() + first, nodes_end, node);
        local = static_cast<int>(found - (block_nodes_.begin() + first));
        if (found == nodes_end) block_nodes_.push_back(node);
        slot = groups[p] == kNodeEulerGroup ? 0 : 3;
      }
      param_local_.push_back(local);
      param_slot_.push_back(slot);
    }
    const int n = static_cast<int>(block_nodes_.size()) - first;
    max_nodes_ = std::max(max_nodes_, n);
    max_rows_ = std::max(max_rows_, energy_.BlockRows(b));
    for (int u = 0; u < n; ++u)
      for (int v = u + 1; v < n; ++v) {
        const int k = block_nodes_[first + u], l = block_nodes_[first + v];
        pairs.emplace_back(std::min(k, l), std::max(k, l));
      }
  }
  param_begin_.push_back(static_cast<int>(param_local_.size()));
  node_begin_.push_back(static_cast<int>(block_nodes_.size()));
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  pairs_ = pairs;
  h_.assign(pairs_.size(), Block6::Zero());
  diagonal_pair_.resize(num_nodes_);
  const auto find_pair = [this](int k, int l) {
    const std::pair<int, int> key(std::min(k, l), std::max(k, l));
    return static_cast<int>(std::lower_bound(pairs_.begin(), pairs_.end(), key) - pairs_.begin());
  };
  for (int k = 0; k < num_nodes_; ++k) diagonal_pair_[k] = find_pair(k, k);
  for (int b = 0; b < num_blocks; ++b) {
    const int first = node_begin_[b], n = node_begin_[b + 1] - first;
    pair_begin_.push_back(static_cast<int>(pair_of_.size()));
    for (int u = 0; u < n; ++u)
      for (int v = u; v < n; ++v)
        pair_of_.push_back(find_pair(block_nodes_[first + u], block_nodes_[first + v]));
  }
  scratch_.resize(static_cast<size_t>(max_rows_) * kNodeSize * max_nodes_);
  r_active_.resize(max_rows_);

  // The upper triangle of H: every pair's 6 x 6 block (the diagonal's upper half).
  const int size = kNodeSize * num_nodes_;
  std::vector<Eigen::Triplet<double>> entries;
  for (const auto& [k, l] : pairs_)
    for (int c = 0; c < kNodeSize; ++c)
      for (int r = 0; r < (k == l ? c + 1 : kNodeSize); ++r)
        entries.emplace_back(kNodeSize * k + r, kNodeSize * l + c, 1.0);
  damped_.resize(size, size);
  damped_.setFromTriplets(entries.begin(), entries.end());
  damped_.makeCompressed();
  value_of_.resize(pairs_.size() * kNodeSize);
  for (size_t i = 0; i < pairs_.size(); ++i) {
    const auto [k, l] = pairs_[i];
    for (int c = 0; c < kNodeSize; ++c) {
      const int column = kNodeSize * l + c;
      const int* rows = damped_.innerIndexPtr();
      const int* first = rows + damped_.outerIndexPtr()[column];
      const int* last = rows + damped_.outerIndexPtr()[column + 1];
      value_of_[i * kNodeSize + c] =
          static_cast<int>(std::lower_bound(first, last, kNodeSize * k) - rows);
    }
  }
  g_.resize(size);
  damping_.resize(size);
  preconditioner_.resize(num_nodes_);
}

void NodeBlockSolver::Impl::Visit(const FrameEnergy::BlockJacobian& block) {
  const int b = block.block, rows = block.rows;
  const int p_begin = param_begin_[b], num_params = param_begin_[b + 1] - p_begin;
  const int first = node_begin_[b], n = node_begin_[b + 1] - first;
  if (n == 0 || block.rho[1] <= 0.0) return;
  const int width = kNodeSize * n;
  // The rows with a non-zero Jacobian entry (a silhouette block is non-zero only in the
  // cameras where its vertex is on the boundary), gathered as [A_u T_u] per local node u.
  double* j = scratch_.data();
  int num_active = 0;
  double* residuals = r_active_.data();
  for (int r = 0; r < rows; ++r) {
    bool any = false;
    for (int p = 0; p < num_params && !any; ++p) {
      if (param_local_[p_begin + p] < 0 || !block.jacobians[p]) continue;
      const double* row = block.jacobians[p] + 3 * r;
      any = row[0] != 0.0 || row[1] != 0.0 || row[2] != 0.0;
    }
    if (!any) continue;
    double* out = j + num_active * width;
    std::fill(out, out + width, 0.0);
    for (int p = 0; p < num_params; ++p) {
      const int local = param_local_[p_begin + p];
      if (local < 0 || !block.jacobians[p]) continue;
      const double* row = block.jacobians[p] + 3 * r;
      std::copy(row, row + 3, out + kNodeSize * local + param_slot_[p_begin + p]);
    }
    residuals[num_active++] = block.residuals[r];
  }
  if (num_active == 0) return;
  CorrectForRobustLoss(block, num_active, width, j, residuals);
  const int* pair = pair_of_.data() + pair_begin_[b];
  for (int u = 0; u < n; ++u) {
    const int k = block_nodes_[first + u];
    Eigen::Matrix<double, kNodeSize, 1> gradient = Eigen::Matrix<double, kNodeSize, 1>::Zero();
    for (int i = 0; i < num_active; ++i)
      gradient += residuals[i] * Eigen::Map<const Eigen::Matrix<double, kNodeSize, 1>>(
                                     j + i * width + kNodeSize * u);
    g_.segment<kNodeSize>(kNodeSize * k) += gradient;
    for (int v = u; v < n; ++v) {
      const int l = block_nodes_[first + v];
      Block6 product = Block6::Zero();
      for (int i = 0; i < num_active; ++i) {
        const double* row = j + i * width;
        product.noalias() +=
            Eigen::Map<const Eigen::Matrix<double, kNodeSize, 1>>(row + kNodeSize * u) *
            Eigen::Map<const Eigen::Matrix<double, 1, kNodeSize>>(row + kNodeSize * v);
      }
      Block6& h = h_[*pair++];
      if (k <= l) {
        h += product;
      } else {
        h += product.transpose();
      }
    }
  }
}

bool NodeBlockSolver::Impl::EvaluateJacobians(bool new_point, double* cost, std::string* error) {
  for (Block6& h : h_) h.setZero();
  g_.setZero();
  return energy_.TryEvaluateBlocks(kDeformationGroups, new_point, cost, this, error);
}

void NodeBlockSolver::Impl::Multiply(const Eigen::VectorXd& x, bool damped,
                                     Eigen::VectorXd* y) const {
  if (damped) {
    *y = damping_.cwiseProduct(x);
  } else {
    y->setZero(x.size());
  }
  for (size_t i = 0; i < pairs_.size(); ++i) {
    const auto [k, l] = pairs_[i];
    y->segment<kNodeSize>(kNodeSize * k).noalias() += h_[i] * x.segment<kNodeSize>(kNodeSize * l);
    if (k != l)
      y->segment<kNodeSize>(kNodeSize * l).noalias() +=
          h_[i].transpose() * x.segment<kNodeSize>(kNodeSize * k);
  }
}

bool NodeBlockSolver::Impl::SolveCholesky(Eigen::VectorXd* delta) {
  double* values = damped_.valuePtr();
  for (size_t i = 0; i < pairs_.size(); ++i) {
    const auto [k, l] = pairs_[i];
    const Block6& h = h_[i];
    for (int c = 0; c < kNodeSize; ++c) {
      double* column = values + value_of_[i * kNodeSize + c];
      const int count = k == l ? c + 1 : kNodeSize;
      for (int r = 0; r < count; ++r) column[r] = h(r, c);
      if (k == l) column[c] += damping_[kNodeSize * k + c];
    }
  }
  if (!analysed_) {
    cholesky_.analyzePattern(damped_);
    analysed_ = true;
  }
  cholesky_.factorize(damped_);
  if (cholesky_.info() != Eigen::Success) return false;
  *delta = cholesky_.solve(-g_);
  return delta->allFinite();
}

bool NodeBlockSolver::Impl::SolveConjugateGradients(Eigen::VectorXd* delta, int* iterations) {
  for (int k = 0; k < num_nodes_; ++k) {
    Block6 block = h_[diagonal_pair_[k]];
    block.diagonal() += damping_.segment<kNodeSize>(kNodeSize * k);
    preconditioner_[k].compute(block);
    if (preconditioner_[k].info() != Eigen::Success) return false;
  }
  const auto precondition = [this](const Eigen::VectorXd& r, Eigen::VectorXd* z) {
    for (int k = 0; k < num_nodes_; ++k)
      z->segment<kNodeSize>(kNodeSize * k) =
          preconditioner_[k].solve(r.segment<kNodeSize>(kNodeSize * k));
  };
  delta->setZero(g_.size());
  cg_r_ = -g_;
  const double target = options_.cg_tolerance * cg_r_.norm();
  cg_z_.resize(g_.size());
  precondition(cg_r_, &cg_z_);
  cg_p_ = cg_z_;
  double rz = cg_r_.dot(cg_z_);
  for (int i = 0; i < options_.max_cg_iterations && cg_r_.norm() > target; ++i) {
    Multiply(cg_p_, true, &cg_q_);
    const double curvature = cg_p_.dot(cg_q_);
    if (!(curvature > 0)) return i > 0;
    const double alpha = rz / curvature;
    *delta += alpha * cg_p_;
    cg_r_ -= alpha * cg_q_;
    precondition(cg_r_, &cg_z_);
    const double rz_next = cg_r_.dot(cg_z_);
    cg_p_ = cg_z_ + (rz_next / rz) * cg_p_;
    rz = rz_next;
    ++*iterations;
  }
  return delta->allFinite();
}

double NodeBlockSolver::Impl::ParameterNorm() const {
  const FrameParameters& parameters = energy_.parameters();
  return std::sqrt(parameters.node_euler().squaredNorm() +
                   parameters.node_translation().squaredNorm());
}

void NodeBlockSolver::Impl::Move(const Eigen::VectorXd& delta, double sign) {
  FrameParameters& parameters = energy_.parameters();
  for (int k = 0; k < num_nodes_; ++k) {
    double* euler = parameters.euler_block(k);
    double* translation = parameters.node_translation_block(k);
    for (int j = 0; j < 3; ++j) {
      euler[j] += sign * delta[kNodeSize * k + j];
      translation[j] += sign * delta[kNodeSize * k + 3 + j];
    }
  }
}

NodeBlockSolverSummary NodeBlockSolver::Impl::Solve(double initial_radius) {
  return SolveLevenbergMarquardt(this, options_, initial_radius);
}

NodeBlockSolver::NodeBlockSolver(FrameEnergy* energy, const NodeBlockSolverOptions& options)
    : impl_(std::make_unique<Impl>(energy, options)) {}

NodeBlockSolver::~NodeBlockSolver() = default;

NodeBlockSolverSummary NodeBlockSolver::Solve(double initial_radius) {
  return impl_->Solve(initial_radius);
}

double NodeBlockSolver::EvaluateNormalEquations() { return impl_->EvaluateNormalEquations(); }

const Eigen::VectorXd& NodeBlockSolver::Gradient() const { return impl_->gradient(); }

Eigen::VectorXd NodeBlockSolver::MultiplyNormal(const Eigen::VectorXd& x) const {
  if (x.size() != impl_->gradient().size())
    throw Error("node block solver: a vector of the wrong size");
  return impl_->MultiplyNormal(x);
}

}  // namespace deepcap
