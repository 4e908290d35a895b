// Levenberg-Marquardt over the embedded graph's node parameters (A_k, T_k) of a FrameEnergy with
// everything else held: MVBL's deformation stage. Same iteration as Ceres' trust region
// (Jacobi-scaled Levenberg-Marquardt, its radius updates and step acceptance), but the normal
// equations are assembled in 6 x 6 node blocks from the rows that are non-zero: a vertex's
// silhouette block has rows in every camera but is non-zero only where the vertex is on a
// boundary, and Ceres' SPARSE_NORMAL_CHOLESKY pays for every structural row. The pattern (which
// node pairs share a residual block) is fixed by the energy, so CHOLMOD's symbolic analysis is
// done once for all frames and each step is one numeric supernodal factorisation.
#pragma once

#include <memory>
#include <string>

#include "losses/frame_energy.h"
#include "solve/levenberg_marquardt.h"

namespace deepcap {

// How each step's damped normal equations are solved: exactly by CHOLMOD's supernodal Cholesky
// (analysed once), or by conjugate gradients preconditioned with the inverse 6 x 6 node blocks
// (each iteration one product with the node-block H), stopped at a relative residual.
enum class NodeBlockLinearSolver { kCholesky, kConjugateGradients };

// The Levenberg-Marquardt options (solve/levenberg_marquardt.h: at most 6 steps by default) and
// the linear solver's.
struct NodeBlockSolverOptions : LevenbergMarquardtOptions {
  NodeBlockSolverOptions() { max_iterations = 6; }
  NodeBlockLinearSolver linear_solver = NodeBlockLinearSolver::kConjugateGradients;
  int max_cg_iterations = 100;
  // |H d + g| / |g| at which conjugate gradients stop. On 40 DDC test frames 3e-2 and 1e-2 give
  // the same accuracy as exact steps (AMVIoU within 0.05 points) with a third fewer iterations.
  double cg_tolerance = 3e-2;
};

// inner_iterations: the conjugate gradients' iterations over all steps.
using NodeBlockSolverSummary = LevenbergMarquardtSummary;

class NodeBlockSolver final {
 public:
  // `energy` (with a graph) must outlive the solver; its blocks fix the pattern.
  NodeBlockSolver(FrameEnergy* energy, const NodeBlockSolverOptions& options);
  ~NodeBlockSolver();

  // Solves from the energy's current A, T and leaves the solution there, starting with the trust
  // region `initial_radius` (<= 0: the options'; MVBL passes the previous frame's final radius, as
  // consecutive frames have similar curvature and fewer first steps are then rejected). Throws
  // Error when the energy cannot be evaluated at its start; failed trial steps are rejected.
  NodeBlockSolverSummary Solve(double initial_radius = 0);

  // For tests: evaluates the normal equations at the energy's parameters and returns the cost;
  // then Gradient() is J^T r and MultiplyNormal(x) J^T J x, over the node parameters in
  // node-major order (6k + [A_k, T_k]).
  double EvaluateNormalEquations();
  const Eigen::VectorXd& Gradient() const;
  Eigen::VectorXd MultiplyNormal(const Eigen::VectorXd& x) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace deepcap
