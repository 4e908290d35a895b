#include "losses/arap_cost.h"

#include <ceres/sized_cost_function.h>

#include "core/rotation.h"

namespace deepcap {
namespace {

// d = R(A_k)(G_l - G_k) + G_k + T_k - (G_l + T_l); analytic Jacobians (the blocks are many: two
// per graph edge, so autodiff's Jets cost a noticeable share of a training sample).
class ArapCost final : public ceres::SizedCostFunction<3, 3, 3, 3> {
 public:
  ArapCost(const Eigen::Vector3d& g_k, const Eigen::Vector3d& g_l) : edge_(g_l - g_k) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> t_k(parameters[1]), t_l(parameters[2]);
    Eigen::Map<Eigen::Vector3d> d(residuals);
    d = EulerZYXToRotationMatrix(parameters[0]) * edge_ - edge_ + t_k - t_l;
    if (!jacobians) return true;
    using Block = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;
    if (jacobians[0]) {
      Eigen::Matrix3d derivatives[3];
      EulerZYXDerivatives(parameters[0], derivatives);
      Block j(jacobians[0]);
      for (int a = 0; a < 3; ++a) j.col(a) = derivatives[a] * edge_;
    }
    if (jacobians[1]) {
      Block j(jacobians[1]);
      j.setIdentity();
    }
    if (jacobians[2]) {
      Block j(jacobians[2]);
      j = -Eigen::Matrix3d::Identity();
    }
    return true;
  }

 private:
  const Eigen::Vector3d edge_;  // G_l - G_k
};

}  // namespace

std::unique_ptr<ceres::CostFunction> MakeArapCost(const EmbeddedGraph& graph, int k, int l) {
  return std::make_unique<ArapCost>(graph.node_position[k], graph.node_position[l]);
}

std::unique_ptr<ceres::LossFunction> MakeArapLoss(double weight, double u_kl,
                                                  double soft_l1_scale_mm) {
  return std::make_unique<ceres::ScaledLoss>(new ceres::SoftLOneLoss(soft_l1_scale_mm),
                                             weight * u_kl, ceres::TAKE_OWNERSHIP);
}

}  // namespace deepcap
