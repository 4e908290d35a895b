#include "losses/silhouette_cost.h"

#include <algorithm>

#include "core/error.h"
#include "core/rotation.h"

namespace deepcap {
namespace {

// Per-thread Jacobian scratch, so that Evaluate does not allocate once its thread is warm.
struct Scratch {
  Eigen::Matrix<double, Eigen::Dynamic, 3> dr_dv, dr_dy;
  Eigen::Matrix<double, 3, Eigen::Dynamic> dv_ddofs;
};

Scratch& GetScratch() {
  thread_local Scratch scratch;
  return scratch;
}

// Resizes without reallocating when the size is unchanged (the common case).
template <typename Matrix>
void Fit(Matrix* m, int rows, int cols) {
  if (m->rows() != rows || m->cols() != cols) m->resize(rows, cols);
}

}  // namespace

SilhouetteCost::SilhouetteCost(const FrameState& state, const FrameObservations& observations,
                               int vertex, double weight, double data_to_model_weight, int rows,
                               bool with_pose)
    : state_(state),
      observations_(observations),
      vertex_(vertex),
      sqrt_weight_(std::sqrt(weight)),
      sqrt_data_to_model_weight_(std::sqrt(data_to_model_weight)),
      stride_(state.has_contours() ? 4 : 1),
      compact_(rows > 0),
      with_pose_(with_pose) {
  const EmbeddedGraph* graph = state.graph();
  if (!graph) throw Error("silhouette cost: needs an embedded graph");
  if (static_cast<int>(observations.distance_fields.size()) != state.rig().Size())
    throw Error("silhouette cost: expected one distance field per camera");
  set_num_residuals(compact_ ? rows : stride_ * state.rig().Size());
  for (int e = graph->vertex_begin[vertex]; e < graph->vertex_begin[vertex + 1]; ++e) {
    mutable_parameter_block_sizes()->push_back(3);  // A_k
    mutable_parameter_block_sizes()->push_back(3);  // T_k
  }
  if (with_pose) {
    mutable_parameter_block_sizes()->push_back(state.NumDofs());
    mutable_parameter_block_sizes()->push_back(3);  // t
  }
}

double SilhouetteCost::DirectionalWeight(const FrameState& state, const DistanceField& field,
                                         int camera, int vertex) {
  const Eigen::Vector2d& pixel = state.projected(camera)[vertex];
  if (!field.IsForeground(pixel)) return 1.0;
  // The vertex normal's direction in the image.
  const Camera& cam = state.rig().cameras[camera];
  const Eigen::Vector3d& v = state.vertices_in_world()[vertex];
  const Eigen::Vector3d tip = v + 10.0 * state.normals_in_world()[vertex];
  const Eigen::Vector2d normal_2d = cam.Project<double>(tip) - pixel;
  return normal_2d.dot(field.OutwardNormal(pixel)) < 0 ? 0.0 : 1.0;
}

bool SilhouetteCost::Evaluate(double const* const* parameters, double* residuals,
                              double** jacobians) const {
  const EmbeddedGraph& graph = *state_.graph();
  const int begin = graph.vertex_begin[vertex_], count = graph.vertex_begin[vertex_ + 1] - begin;
  const int cameras = state_.rig().Size();
  bool any_boundary = false;
  for (int c = 0; c < cameras; ++c) any_boundary |= state_.IsBoundary(c, vertex_);
  const int rows = num_residuals();
  std::fill(residuals, residuals + rows, 0.0);
  if (!any_boundary) {  // the common case: nothing to pull
    if (jacobians) {
      const std::vector<int32_t>& sizes = parameter_block_sizes();
      for (size_t b = 0; b < sizes.size(); ++b)
        if (jacobians[b]) std::fill(jacobians[b], jacobians[b] + sizes[b] * rows, 0.0);
    }
    return true;
  }
  // Y = sum_k w_k (R(A_k)(V^ - G_k) + G_k + T_k), V = S Y + s (Eq. 9, 10 and t).
  const Eigen::Vector3d& rest = state_.character().mesh.vertices[vertex_];
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  for (int e = 0; e < count; ++e) {
    const int k = graph.vertex_node[begin + e];
    const Eigen::Vector3d& g = graph.node_position[k];
    const Eigen::Map<const Eigen::Vector3d> t(parameters[2 * e + 1]);
    y += graph.vertex_weight[begin + e] *
         (EulerZYXToRotationMatrix(parameters[2 * e]) * (rest - g) + g + t);
  }
  const Eigen::Matrix3d& skinning = state_.vertex_skinning_rotation(vertex_);
  Eigen::Vector3d v = skinning * y + state_.vertex_skinning_translation(vertex_);
  const int pose_block = 2 * count, translation_block = 2 * count + 1;
  if (with_pose_)  // t from its parameter block (the state's is folded into the skinning's)
    v += Eigen::Map<const Eigen::Vector3d>(parameters[translation_block]) -
         state_.parameters().translation();

  Scratch& scratch = GetScratch();
  auto& dr_dv = scratch.dr_dv;
  Fit(&dr_dv, rows, 3);
  dr_dv.setZero();
  // Places residual r with row Jacobian d (w.r.t. v): at `row` in the full layout, else in the
  // next compact row, the last one collecting the root-sum-square of the overflow.
  int next = 0;
  double overflow_squared = 0.0;
  Eigen::RowVector3d overflow_gradient = Eigen::RowVector3d::Zero();
  auto emit = [&](int row, double r, const Eigen::RowVector3d& d) {
    if (!compact_) {
      residuals[row] = r;
      dr_dv.row(row) = d;
    } else if (next < rows - 1) {
      residuals[next] = r;
      dr_dv.row(next++) = d;
    } else {
      overflow_squared += r * r;
      overflow_gradient += r * d;
    }
  };
  for (int c = 0; c < cameras; ++c) {
    const DistanceField& field = observations_.distance_fields[c];
    if (!state_.IsBoundary(c, vertex_) || field.width() == 0) continue;
    const Camera& camera = state_.rig().cameras[c];
    const Eigen::Vector2d pixel = camera.Project<double>(v);
    const Eigen::Matrix<double, 2, 3> dpixel_dv =
        jacobians ? camera.ProjectJacobian(v) : Eigen::Matrix<double, 2, 3>::Zero();
    const double scale = sqrt_weight_ * DirectionalWeight(state_, field, c, vertex_);
    if (scale != 0.0) {
      Eigen::Vector2d gradient;
      const double r = scale * field.ValueAndGradient(pixel, &gradient);
      emit(stride_ * c, r, scale * gradient.transpose() * dpixel_dv);
    }
    if (const ContourPull* pull = state_.Pull(c, vertex_)) {
      const double s = sqrt_data_to_model_weight_ / state_.options().data_to_model_radius_px;
      const double sn = s * std::sqrt(static_cast<double>(pull->count));
      emit(stride_ * c + 1, sn * (pixel.x() - pull->mean.x()), sn * dpixel_dv.row(0));
      emit(stride_ * c + 2, sn * (pixel.y() - pull->mean.y()), sn * dpixel_dv.row(1));
      emit(stride_ * c + 3, s * std::sqrt(std::max(pull->spread, 0.0)), Eigen::RowVector3d::Zero());
    }
  }
  if (overflow_squared > 0.0) {
    const double root = std::sqrt(overflow_squared);
    residuals[rows - 1] = root;
    dr_dv.row(rows - 1) = overflow_gradient / root;
  }
  if (!jacobians) return true;
  auto& dr_dy = scratch.dr_dy;
  Fit(&dr_dy, rows, 3);
  dr_dy.noalias() = dr_dv * skinning;
  Eigen::Matrix3d derivatives[3];
  for (int e = 0; e < count; ++e) {
    const int k = graph.vertex_node[begin + e];
    const double w = graph.vertex_weight[begin + e];
    if (jacobians[2 * e]) {
      EulerZYXDerivatives(parameters[2 * e], derivatives);
      const Eigen::Vector3d local = rest - graph.node_position[k];
      Eigen::Matrix3d dy_da;
      for (int a = 0; a < 3; ++a) dy_da.col(a) = w * (derivatives[a] * local);
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(jacobians[2 * e], rows,
                                                                            3)
          .noalias() = dr_dy * dy_da;
    }
    if (jacobians[2 * e + 1]) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(jacobians[2 * e + 1],
                                                                            rows, 3) = w * dr_dy;
    }
  }
  if (with_pose_ && jacobians[translation_block]) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        jacobians[translation_block], rows, 3) = dr_dv;
  }
  if (with_pose_ && jacobians[pose_block]) {
    // v = sum_k w_k (R_sk,k y + t_sk,k) + t, so dv/d dofs = sum_k w_k (dR_sk,k y + dt_sk,k).
    const int num_dofs = state_.NumDofs();
    auto& dv_ddofs = scratch.dv_ddofs;
    Fit(&dv_ddofs, 3, num_dofs);
    dv_ddofs.setZero();
    for (int e = 0; e < count; ++e)
      state_.AddNodePointJacobian(graph.vertex_node[begin + e], graph.vertex_weight[begin + e], y,
                                  &dv_ddofs);
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        jacobians[pose_block], rows, num_dofs)
        .noalias() = dr_dv * dv_ddofs;
  }
  return true;
}

}  // namespace deepcap
