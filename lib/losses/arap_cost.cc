#include "losses/arap_cost.h"

#include <ceres/autodiff_cost_function.h>

#include "core/rotation.h"

namespace deepcap {
namespace {

struct ArapResidual {
  Eigen::Vector3d g_k, g_l;

  template <typename T>
  bool operator()(const T* euler_k, const T* translation_k, const T* translation_l,
                  T* residual) const {
    const Vector3<T> d =
        EulerZYXToRotationMatrix(euler_k) * (g_l - g_k).cast<T>() + g_k.cast<T>() - g_l.cast<T>();
    for (int c = 0; c < 3; ++c) residual[c] = d[c] + translation_k[c] - translation_l[c];
    return true;
  }
};

}  // namespace

std::unique_ptr<ceres::CostFunction> MakeArapCost(const EmbeddedGraph& graph, int k, int l) {
  return std::make_unique<ceres::AutoDiffCostFunction<ArapResidual, 3, 3, 3, 3>>(
      new ArapResidual{graph.node_position[k], graph.node_position[l]});
}

std::unique_ptr<ceres::LossFunction> MakeArapLoss(double weight, double u_kl,
                                                  double soft_l1_scale_mm) {
  return std::make_unique<ceres::ScaledLoss>(new ceres::SoftLOneLoss(soft_l1_scale_mm),
                                             weight * u_kl, ceres::TAKE_OWNERSHIP);
}

}  // namespace deepcap
