// As-rigid-as-possible loss L_arap (Eq. 13) for one directed graph edge (k, l):
//   d_kl = R(A_k)(G_l - G_k) + G_k + T_k - (G_l + T_l)   (mm, 3 residuals)
// The paper's L1 norm ||d_kl||_1 is realised by the smooth robust loss MakeArapLoss (Ceres
// SoftLOneLoss, ~2 a ||d|| for ||d|| >> a), scaled by weight * u_kl. Sum over both directions
// of every edge, as the paper's sum over k and l in N(k).
// Parameter blocks: A_k, T_k, T_l (3 each). Analytic Jacobians.
#pragma once

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <memory>

#include "model/embedded_graph.h"

namespace deepcap {

std::unique_ptr<ceres::CostFunction> MakeArapCost(const EmbeddedGraph& graph, int k, int l);

// ScaledLoss(SoftLOneLoss(soft_l1_scale_mm), weight * u_kl). The caller owns it.
std::unique_ptr<ceres::LossFunction> MakeArapLoss(double weight, double u_kl,
                                                  double soft_l1_scale_mm);

}  // namespace deepcap
