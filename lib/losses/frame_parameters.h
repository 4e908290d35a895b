// The parameters of one frame or training sample, in one fixed block of storage:
//   DOFs theta, alpha (D, the skeleton's DOF units), translation t (3, mm),
//   A: per node k of the embedded graph, Euler ZYX angles A_k (3, rad),
//   T: per node k, translation T_k (3, mm).
// Ceres parameter blocks point into this storage, so it is allocated once at construction and
// can be neither resized, copied nor moved: no caller can invalidate those addresses. Gradients
// over a set of groups are laid out in the storage's order: dofs, t, A_0..A_{K-1}, T_0..T_{K-1}.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace deepcap {

enum ParameterGroup : unsigned {
  kDofsGroup = 1u << 0,
  kTranslationGroup = 1u << 1,
  kNodeEulerGroup = 1u << 2,        // A, 3K values
  kNodeTranslationGroup = 1u << 3,  // T, 3K values
  kPoseGroups = kDofsGroup | kTranslationGroup,
  kDeformationGroups = kNodeEulerGroup | kNodeTranslationGroup,
  kAllGroups = kPoseGroups | kDeformationGroups,
};

class FrameParameters final {
 public:
  FrameParameters(int num_dofs, int num_nodes);
  FrameParameters(const FrameParameters&) = delete;
  FrameParameters& operator=(const FrameParameters&) = delete;

  int NumDofs() const { return num_dofs_; }
  int NumNodes() const { return num_nodes_; }

  Eigen::Map<Eigen::VectorXd> dofs() { return {dofs_block(), num_dofs_}; }
  Eigen::Map<const Eigen::VectorXd> dofs() const { return {dofs_block(), num_dofs_}; }
  Eigen::Map<Eigen::Vector3d> translation() {
    return Eigen::Map<Eigen::Vector3d>(translation_block());
  }
  Eigen::Map<const Eigen::Vector3d> translation() const {
    return Eigen::Map<const Eigen::Vector3d>(translation_block());
  }
  Eigen::Map<Eigen::VectorXd> node_euler() { return {euler_block(0), 3 * num_nodes_}; }
  Eigen::Map<const Eigen::VectorXd> node_euler() const { return {euler_block(0), 3 * num_nodes_}; }
  Eigen::Map<Eigen::VectorXd> node_translation() {
    return {node_translation_block(0), 3 * num_nodes_};
  }
  Eigen::Map<const Eigen::VectorXd> node_translation() const {
    return {node_translation_block(0), 3 * num_nodes_};
  }

  double* dofs_block() { return values_.get(); }
  const double* dofs_block() const { return values_.get(); }
  double* translation_block() { return values_.get() + num_dofs_; }
  const double* translation_block() const { return values_.get() + num_dofs_; }
  double* euler_block(int k) { return values_.get() + num_dofs_ + 3 + 3 * k; }
  const double* euler_block(int k) const { return values_.get() + num_dofs_ + 3 + 3 * k; }
  double* node_translation_block(int k) { return euler_block(num_nodes_) + 3 * k; }
  const double* node_translation_block(int k) const { return euler_block(num_nodes_) + 3 * k; }

  // Size-checked writes (Error on a size mismatch). An empty A or T means zero.
  void SetDofs(const Eigen::VectorXd& dofs);
  void SetDeformation(const std::vector<double>& node_euler,
                      const std::vector<double>& node_translation);
  std::vector<double> NodeEulerVector() const;
  std::vector<double> NodeTranslationVector() const;

  // Number of values in the given groups (a group without storage, e.g. A without a graph,
  // counts 0), and the offset of each group within a gradient over `groups`.
  int GroupsSize(unsigned groups) const;
  // For a pointer into this storage: its group and its index within the group; false for a
  // pointer elsewhere.
  bool Locate(const double* value, ParameterGroup* group, int* index) const;
  // Offset of `group` in a gradient over `groups` (-1 when the group is not in `groups`).
  int GroupOffset(unsigned groups, ParameterGroup group) const;

 private:
  int GroupSize(ParameterGroup group) const;

  const int num_dofs_, num_nodes_;
  std::unique_ptr<double[]> values_;
};

}  // namespace deepcap
