// Non-rigid silhouette loss L_sil (Eq. 11) for one template vertex over all cameras: residual
// for camera c is sqrt(weight * rho_ci) * D_c(pi_c(V_i)) when vertex i is in the boundary set
// B_c at the current evaluation point, and 0 otherwise (so the problem's structure stays fixed
// while B_c changes). D_c is the signed distance to the mask contour (px). A camera whose
// distance field is empty (DistanceField()) has no silhouette in this frame: its residuals are 0
// (a training sample's seeded camera subset).
// Directional weight rho (DESIGN.md 4.3): the original flips the pull for a boundary vertex
// inside the foreground whose 2D normal disagrees with the image's outward normal. A flipped
// pull is not the gradient of any cost, which a trust-region solver needs, so such vertices get
// rho = 0 (no pull) and all others rho = 1.
// With the data-to-model option (FrameState::SetContours), each camera has 3 more residuals:
// the contour pixels p assigned to this vertex pull it with sum_p ||pi(V) - p||^2 / R^2
// (R = 30 px), written exactly as sqrt(n) (pi(V) - mean) / R and a constant sqrt(spread) / R,
// scaled by sqrt(data_to_model_weight). Residuals are camera-major: [c * stride + j].
// Compact layout (`rows` > 0): a vertex is a boundary vertex in few cameras at a time, yet the
// normal equations pay for every row, zero or not. With `rows` residuals, the non-zero residuals
// fill them in camera order and, when there are more, the last row holds the root-sum-square of
// the rest (its Jacobian sum_j r_j J_j / that root). Cost and gradient stay exact; only the
// Gauss-Newton curvature of the overflow row is a rank-one summary.
// Parameter blocks: A_k, T_k (3 each) for every node k of the vertex, in the graph's order;
// with `with_pose` (the joint refinement) also the DOFs and t, last. The DOF Jacobian uses the
// FrameState's node skinning derivatives (ModelNeeds::pose_derivatives), so the DOF block must
// be the state's own storage, as in a FrameEnergy; t is read from its block.
// The pose and the boundary sets come from the FrameState (the pose is fixed in the deformation
// stage); the vertex itself is recomputed from the A_k, T_k passed in, so the cost is exact for
// any parameter values (as GradientChecker needs). Analytic Jacobian.
#pragma once

#include <ceres/cost_function.h>

#include "losses/frame_state.h"
#include "losses/observations.h"

namespace deepcap {

class SilhouetteCost final : public ceres::CostFunction {
 public:
  SilhouetteCost(const FrameState& state, const FrameObservations& observations, int vertex,
                 double weight, double data_to_model_weight = 1.0, int rows = 0,
                 bool with_pose = false);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // The directional weight rho in {0, 1} of vertex `vertex` in camera `camera` (see above).
  static double DirectionalWeight(const FrameState& state, const DistanceField& field, int camera,
                                  int vertex);

 private:
  const FrameState& state_;
  const FrameObservations& observations_;
  const int vertex_;
  const double sqrt_weight_;
  const double sqrt_data_to_model_weight_;
  const int stride_;  // residuals per camera: 1, or 4 with the data-to-model term
  const bool compact_;
  const bool with_pose_;
};

}  // namespace deepcap
