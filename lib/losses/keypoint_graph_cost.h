// Sparse keypoint graph loss L_kpg (Eq. 12) for one landmark: the landmark deformed and posed
// through its attached graph node g (weight 1),
//   M = S_g (R(A_g)(L^ - G_g) + G_g + T_g) + s_g + t,
// projected into every camera: residuals sqrt(weight * lambda_m * sigma_cm) (pi_c(M) - p_cm),
// 2 per camera, zero for missing detections (sigma < 0.4). (S_g, s_g) is the node's skinning
// transform at the FrameState's pose (fixed in the deformation stage), world_from_model
// included. lambda_m is read through its pointer at every evaluation (so it can change in place).
// Parameter blocks: A_g, T_g (3 each). Analytic Jacobians; no allocation once a thread is warm.
// With `with_pose` (the joint refinement): blocks A_g, T_g, the DOFs, t; analytic Jacobians, the
// DOF one from the FrameState's node skinning derivatives (ModelNeeds::pose_derivatives), so the
// DOF block must be the state's own storage, as in a FrameEnergy; t is read from its block.
#pragma once

#include <ceres/cost_function.h>

#include <memory>

#include "losses/frame_state.h"
#include "losses/observations.h"

namespace deepcap {

// A new cost function for landmark `landmark`; the caller owns it (or hands it to a Problem).
// `lambda` points at the landmark's hierarchical weight (it must outlive the cost).
std::unique_ptr<ceres::CostFunction> MakeKeypointGraphCost(const FrameState& state,
                                                           const FrameObservations& observations,
                                                           int landmark, double weight,
                                                           const double* lambda,
                                                           bool with_pose = false);

}  // namespace deepcap
