#include "solve/dense_pose_solver.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace deepcap {

class DensePoseSolver::Impl final : public FrameEnergy::BlockVisitor,
                                    public LevenbergMarquardtProblem {
 public:
  Impl(FrameEnergy* energy, const std::vector<int>& held, const LevenbergMarquardtOptions& options,
       bool hold_translation)
      : energy_(*energy), options_(options), translation_columns_(hold_translation ? 0 : 3) {
    const int num_dofs = static_cast<int>(energy->parameters().dofs().size());
    column_of_dof_.assign(num_dofs, -1);
    for (int d = 0; d < num_dofs; ++d) {
      if (std::find(held.begin(), held.end(), d) != held.end()) continue;
      column_of_dof_[d] = static_cast<int>(free_.size());
      free_.push_back(d);
    }
    size_ = static_cast<int>(free_.size()) + translation_columns_;  // the free DOFs, then t
    int max_rows = 0;
    for (int b = 0; b < energy->NumResidualBlocks(); ++b)
      max_rows = std::max(max_rows, energy->BlockRows(b));
    rows_.resize(static_cast<size_t>(max_rows) * size_);
    residuals_.resize(max_rows);
    h_.resize(size_, size_);
    g_.resize(size_);
  }

  const std::vector<int>& free_dofs() const { return free_; }
  const LevenbergMarquardtOptions& options() const { return options_; }
  const Eigen::MatrixXd& hessian() const { return h_; }

  void Visit(const FrameEnergy::BlockJacobian& block) override;

  bool Linearize(bool new_point, double* cost, std::string* error) override {
    h_.setZero();
    g_.setZero();
    if (!energy_.TryEvaluateBlocks(kPoseGroups, new_point, cost, this, error)) return false;
    h_.triangularView<Eigen::StrictlyUpper>() = h_.transpose();
    return true;
  }
  bool EvaluateCost(double* cost, std::string* error) override {
    return energy_.TryEvaluateBlocks(0, true, cost, nullptr, error);
  }
  bool SolveDamped(const Eigen::VectorXd& damping, Eigen::VectorXd* delta, int*) override {
    damped_ = h_;
    damped_.diagonal() += damping;
    llt_.compute(damped_);
    if (llt_.info() != Eigen::Success) return false;
    *delta = llt_.solve(-g_);
    return delta->allFinite();
  }
  Eigen::VectorXd Diagonal() const override { return h_.diagonal(); }
  const Eigen::VectorXd& Gradient() const override { return g_; }
  void Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const override {
    y->noalias() = h_ * x;
  }
  double ParameterNorm() const override {
    // Ceres' |x|: every value of the blocks solved for, the held DOFs included.
    const FrameParameters& parameters = energy_.parameters();
    return std::sqrt(parameters.dofs().squaredNorm() + parameters.translation().squaredNorm());
  }
  void Move(const Eigen::VectorXd& delta, double sign) override {
    FrameParameters& parameters = energy_.parameters();
    for (size_t i = 0; i < free_.size(); ++i) parameters.dofs()[free_[i]] += sign * delta[i];
    if (translation_columns_ > 0) parameters.translation() += sign * delta.tail<3>();
  }

 private:
  FrameEnergy& energy_;
  const LevenbergMarquardtOptions options_;
  const int translation_columns_;  // 3, or 0 with t held
  std::vector<int> free_, column_of_dof_;
  int size_ = 0;
  std::vector<double> rows_, residuals_;  // a block's gathered non-zero rows
  Eigen::MatrixXd h_, damped_;            // J^T J (full after Linearize), H + damping
  Eigen::VectorXd g_;                     // J^T r
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

void DensePoseSolver::Impl::Visit(const FrameEnergy::BlockJacobian& block) {
  if (block.rho[1] <= 0.0) return;
  const std::vector<ParameterGroup>& groups = energy_.BlockGroups(block.block);
  const std::vector<int32_t>& sizes = energy_.BlockSizes(block.block);
  const double* dofs = nullptr;
  const double* translation = nullptr;
  for (size_t p = 0; p < groups.size(); ++p) {
    if (groups[p] == kDofsGroup) dofs = block.jacobians[p];
    if (groups[p] == kTranslationGroup) translation = block.jacobians[p];
  }
  const int num_dofs = static_cast<int>(column_of_dof_.size());
  for (size_t p = 0; p < groups.size(); ++p)
    if (groups[p] == kDofsGroup && sizes[p] != num_dofs)
      throw Error("dense pose solver: a DOF block that is not the whole DOF vector");
  // Gather the free columns of the rows that are not zero there (undetected landmarks, limits
  // not reached). Leaving zero rows out is exact for losses with rho'' <= 0 (Ceres' own), whose
  // correction is a scaling.
  int active = 0;
  for (int r = 0; r < block.rows; ++r) {
    double* out = rows_.data() + static_cast<size_t>(active) * size_;
    bool any = false;
    if (dofs) {
      const double* row = dofs + static_cast<size_t>(r) * num_dofs;
      for (size_t i = 0; i < free_.size(); ++i) any |= (out[i] = row[free_[i]]) != 0.0;
    } else {
      std::fill(out, out + free_.size(), 0.0);
    }
    for (int c = 0; c < translation_columns_; ++c) {
      out[free_.size() + c] = translation ? translation[3 * r + c] : 0.0;
      any |= out[free_.size() + c] != 0.0;
    }
    if (any) residuals_[active++] = block.residuals[r];
  }
  if (active == 0) return;
  CorrectForRobustLoss(block, active, size_, rows_.data(), residuals_.data());
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const Rows> jacobian(rows_.data(), active, size_);
  const Eigen::Map<const Eigen::VectorXd> residual(residuals_.data(), active);
  h_.selfadjointView<Eigen::Lower>().rankUpdate(jacobian.transpose());
  g_.noalias() += jacobian.transpose() * residual;
}

DensePoseSolver::DensePoseSolver(FrameEnergy* energy, const std::vector<int>& held_dofs,
                                 const LevenbergMarquardtOptions& options, bool hold_translation)
    : impl_(std::make_unique<Impl>(energy, held_dofs, options, hold_translation)) {}

DensePoseSolver::~DensePoseSolver() = default;

LevenbergMarquardtSummary DensePoseSolver::Solve(double initial_radius) {
  return SolveLevenbergMarquardt(impl_.get(), impl_->options(), initial_radius);
}

double DensePoseSolver::EvaluateNormalEquations(Eigen::VectorXd* gradient,
                                                Eigen::MatrixXd* hessian) {
  double cost = 0;
  std::string error;
  if (!impl_->Linearize(true, &cost, &error)) throw Error(error);
  *gradient = impl_->Gradient();
  *hessian = impl_->hessian();
  return cost;
}

const std::vector<int>& DensePoseSolver::free_dofs() const { return impl_->free_dofs(); }

}  // namespace deepcap
