// Ceres' Levenberg-Marquardt trust-region iteration (Jacobi scaling, its radius updates and step
// acceptance) for solvers that assemble their own normal equations from a FrameEnergy's blocks:
// the node-block solver of the deformation stage and the dense solver of the pose stage. The
// problem supplies the linear algebra; the loop is the same for both.
#pragma once

#include <Eigen/Core>
#include <string>

#include "losses/frame_energy.h"

namespace deepcap {

struct LevenbergMarquardtOptions {
  int max_iterations = 50;  // linear solves (steps tried), as Ceres' max_num_iterations
  double initial_trust_region_radius = 1e4;
  double function_tolerance = 1e-6;  // relative cost change that ends the solve
  // |dx| <= parameter_tolerance (|x| + parameter_tolerance) ends it too (Ceres' default).
  double parameter_tolerance = 1e-8;
  double min_relative_decrease = 1e-3;
  double min_lm_diagonal = 1e-6, max_lm_diagonal = 1e32;
};

struct LevenbergMarquardtSummary {
  int iterations = 0;  // steps tried
  int successful_steps = 0;
  int inner_iterations = 0;  // of the linear solver (conjugate gradients), over all steps
  double initial_cost = 0, final_cost = 0;
  double final_radius = 0;  // the trust region at the end, a start for the next solve
  // Seconds in the evaluations (model, functors, assembly) and in the linear solves.
  double evaluate_seconds = 0, linear_seconds = 0;
};

// What the loop needs of a problem with normal equations H d = -g over its own parameters.
class LevenbergMarquardtProblem {
 public:
  virtual ~LevenbergMarquardtProblem() = default;
  // H and g at the current parameters, and the cost. `new_point` false: the model was last
  // evaluated at these parameters (by EvaluateCost), which may be reused.
  virtual bool Linearize(bool new_point, double* cost, std::string* error) = 0;
  // The cost at the current parameters (a new point), without Jacobians.
  virtual bool EvaluateCost(double* cost, std::string* error) = 0;
  // Solves (H + diag(damping)) d = -g; false when the system cannot be solved.
  virtual bool SolveDamped(const Eigen::VectorXd& damping, Eigen::VectorXd* delta,
                           int* inner_iterations) = 0;
  virtual Eigen::VectorXd Diagonal() const = 0;  // of H
  virtual const Eigen::VectorXd& Gradient() const = 0;
  virtual void Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const = 0;  // y = H x
  virtual double ParameterNorm() const = 0;  // |x| of the parameters solved for
  virtual void Move(const Eigen::VectorXd& delta, double sign) = 0;  // x += sign * delta
};

// Runs the iteration from the problem's current parameters, leaving the solution there.
// `initial_radius` <= 0: the options'. Throws Error when the start cannot be evaluated; failed
// trial steps are rejected.
LevenbergMarquardtSummary SolveLevenbergMarquardt(LevenbergMarquardtProblem* problem,
                                                  const LevenbergMarquardtOptions& options,
                                                  double initial_radius = 0);

// A block's Jacobian rows (row-major, rows x width) and residuals robustified as Ceres does
// (Triggs et al.'s corrector), so that J^T J and J^T r are those of the robust cost. With
// rho'' > 0 the correction mixes rows: pass all of the block's rows then.
void CorrectForRobustLoss(const FrameEnergy::BlockJacobian& block, int rows, int width,
                          double* jacobian, double* residuals);

}  // namespace deepcap
