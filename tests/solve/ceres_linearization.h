// Ceres' own linearisation of a problem over some of its parameter blocks: the reference the
// solvers that assemble their own normal equations are tested against.
#pragma once

#include <ceres/crs_matrix.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace deepcap::testing {

struct CeresLinearization {
  bool evaluated = false;
  double cost = 0;
  Eigen::VectorXd gradient;                               // J^T r over the blocks, in order
  Eigen::SparseMatrix<double, Eigen::RowMajor> jacobian;  // every residual x the blocks
};

inline CeresLinearization LinearizeWithCeres(ceres::Problem* problem,
                                             const std::vector<double*>& blocks) {
  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = blocks;
  CeresLinearization l;
  std::vector<double> gradient;
  ceres::CRSMatrix crs;
  l.evaluated = problem->Evaluate(options, &l.cost, nullptr, &gradient, &crs);
  l.gradient = Eigen::Map<const Eigen::VectorXd>(gradient.data(), gradient.size());
  l.jacobian = Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>>(
      crs.num_rows, crs.num_cols, static_cast<int>(crs.values.size()), crs.rows.data(),
      crs.cols.data(), crs.values.data());
  return l;
}

}  // namespace deepcap::testing
