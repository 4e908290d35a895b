// Levenberg-Marquardt over the pose parameters of a FrameEnergy (the free DOFs and t, everything
// else held): MVBL's pose stage. Ceres' iteration (solve/levenberg_marquardt.h) on dense normal
// equations over the free DOFs only. With Ceres, holding DOFs took a SubsetManifold, whose
// Jacobian product Ceres computes densely for every block at every iteration (28 % of the
// stage), besides its per-solve preprocessing; here the held DOFs' columns are never gathered.
#pragma once

#include <memory>
#include <vector>

#include "losses/frame_energy.h"
#include "solve/levenberg_marquardt.h"

namespace deepcap {

class DensePoseSolver final {
 public:
  // `energy` must outlive the solver. `held_dofs`: the DOFs kept at their values (sorted or not);
  // `hold_translation`: t too.
  DensePoseSolver(FrameEnergy* energy, const std::vector<int>& held_dofs,
                  const LevenbergMarquardtOptions& options, bool hold_translation = false);
  ~DensePoseSolver();

  // Solves from the energy's current DOFs and t and leaves the solution there, starting with the
  // trust region `initial_radius` (<= 0: the options'). Throws Error when the energy cannot be
  // evaluated at its start; failed trial steps are rejected.
  LevenbergMarquardtSummary Solve(double initial_radius = 0);

  // For tests: the normal equations at the energy's parameters over [free DOFs, t unless held]
  // (J^T r and J^T J), and the cost.
  double EvaluateNormalEquations(Eigen::VectorXd* gradient, Eigen::MatrixXd* hessian);
  const std::vector<int>& free_dofs() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace deepcap
