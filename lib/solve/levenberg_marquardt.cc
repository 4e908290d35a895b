#include "solve/levenberg_marquardt.h"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "core/stopwatch.h"

namespace deepcap {
namespace {

// Ceres' Jacobi-scaled damping: with column scales s_i = 1 / (1 + sqrt(H_ii)), the damping is
// clamp(s_i^2 H_ii) / radius in the scaled problem, i.e. that / s_i^2 here.
void Damping(const Eigen::VectorXd& diagonal, double radius, const LevenbergMarquardtOptions& o,
             Eigen::VectorXd* damping) {
  damping->resize(diagonal.size());
  for (Eigen::Index i = 0; i < diagonal.size(); ++i) {
    const double hii = diagonal[i];
    const double scale = 1.0 / (1.0 + std::sqrt(std::max(hii, 0.0)));
    const double scaled = std::clamp(hii * scale * scale, o.min_lm_diagonal, o.max_lm_diagonal);
    (*damping)[i] = scaled / (scale * scale) / radius;
  }
}

}  // namespace

LevenbergMarquardtSummary SolveLevenbergMarquardt(LevenbergMarquardtProblem* problem,
                                                  const LevenbergMarquardtOptions& options,
                                                  double initial_radius) {
  LevenbergMarquardtSummary summary;
  double cost = 0;
  std::string error;
  auto start = std::chrono::steady_clock::now();
  if (!problem->Linearize(true, &cost, &error)) throw Error(error);
  summary.evaluate_seconds += SecondsSince(start);
  summary.initial_cost = cost;
  double radius = initial_radius > 0 ? initial_radius : options.initial_trust_region_radius;
  double decrease = 2.0;
  Eigen::VectorXd delta, h_delta, damping;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    ++summary.iterations;
    start = std::chrono::steady_clock::now();
    Damping(problem->Diagonal(), radius, options, &damping);
    const bool solved = problem->SolveDamped(damping, &delta, &summary.inner_iterations);
    summary.linear_seconds += SecondsSince(start);
    double model_reduction = 0;
    if (solved) {
      // Model reduction -(g^T d + 1/2 d^T H d) with the undamped H.
      problem->Multiply(delta, &h_delta);
      model_reduction = -(problem->Gradient().dot(delta) + 0.5 * delta.dot(h_delta));
      const double x_norm = problem->ParameterNorm();
      if (delta.norm() <= options.parameter_tolerance * (x_norm + options.parameter_tolerance))
        break;  // converged: the step no longer moves the parameters
    }
    bool accepted = false;
    double new_cost = cost;
    if (solved && model_reduction > 0) {
      problem->Move(delta, 1.0);
      start = std::chrono::steady_clock::now();
      const bool evaluated = problem->EvaluateCost(&new_cost, &error);
      summary.evaluate_seconds += SecondsSince(start);
      const double quality = (cost - new_cost) / model_reduction;
      accepted = evaluated && std::isfinite(new_cost) && quality > options.min_relative_decrease;
      if (accepted) {
        radius = std::min(1e16, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2 * quality - 1, 3)));
        decrease = 2.0;
      } else {
        problem->Move(delta, -1.0);
      }
    }
    if (!accepted) {
      radius /= decrease;
      decrease *= 2.0;
      continue;
    }
    ++summary.successful_steps;
    const double relative_change = (cost - new_cost) / std::max(cost, 1e-300);
    cost = new_cost;
    if (relative_change < options.function_tolerance || iteration + 1 == options.max_iterations)
      break;
    start = std::chrono::steady_clock::now();
    // The model is current (the accepted point was the last evaluated).
    if (!problem->Linearize(false, &new_cost, &error)) throw Error(error);
    summary.evaluate_seconds += SecondsSince(start);
  }
  summary.final_cost = cost;
  summary.final_radius = radius;
  return summary;
}

void CorrectForRobustLoss(const FrameEnergy::BlockJacobian& block, int rows, int width,
                          double* jacobian_data, double* residual_data) {
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<Rows> jacobian(jacobian_data, rows, width);
  Eigen::Map<Eigen::VectorXd> residual(residual_data, rows);
  // J <- sqrt(rho') (J - alpha/s r r^T J), r <- sqrt(rho') / (1 - alpha) r.
  const double sqrt_rho1 = std::sqrt(block.rho[1]);
  if (block.squared > 0.0 && block.rho[2] > 0.0) {
    const double d = 1.0 + 2.0 * block.squared * block.rho[2] / block.rho[1];
    const double alpha = 1.0 - std::sqrt(d);
    const Eigen::RowVectorXd rtj = residual.transpose() * jacobian;
    jacobian -= (alpha / block.squared) * residual * rtj;
    residual *= 1.0 / (1.0 - alpha);
  }
  if (sqrt_rho1 != 1.0) {
    jacobian *= sqrt_rho1;
    residual *= sqrt_rho1;
  }
}

}  // namespace deepcap
