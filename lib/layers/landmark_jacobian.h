// Analytic Jacobian of the landmark world positions with respect to the DOF vector, for the
// forward kinematics of model/kinematics.h. A landmark attached to joint j moves with every
// ancestor-or-self joint a of j; a DOF d drives a with weight w, so
//   revolute a:  dP/d dof_d += w * axis_a_in_world x (P - origin_a)
//   prismatic a: dP/d dof_d += w * axis_a_in_world
// with axis_a_in_world = world_from_joint[a].rotation * axis_a (the joint's own motion does not
// change its axis) and origin_a = world_from_joint[a].translation. The sparsity pattern (which
// DOFs move which landmark) is fixed, so it is built once and Compute only writes its entries.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rigid_transform.h"
#include "model/landmarks.h"
#include "model/skeleton.h"

namespace deepcap {

class LandmarkJacobian {
 public:
  // One (landmark, DOF) pair of the pattern; its column is the sum of its terms.
  struct Entry {
    int landmark;
    int dof;
    int first_term;  // into terms()
    int num_terms;
  };
  struct Term {
    int joint;
    double weight;
    bool revolute;
  };

  LandmarkJacobian(const Skeleton& skeleton, const LandmarkSet& landmarks);

  int NumLandmarks() const { return static_cast<int>(entry_begin_.size()) - 1; }
  int NumDofs() const { return num_dofs_; }
  int NumEntries() const { return static_cast<int>(entries_.size()); }
  const std::vector<Entry>& entries() const { return entries_; }
  const std::vector<Term>& terms() const { return terms_; }
  // Entries of landmark m are [EntryBegin(m), EntryBegin(m + 1)), sorted by DOF.
  int EntryBegin(int m) const { return entry_begin_[m]; }
  // For each DOF: true when it moves every landmark by the same vector (it drives only prismatic
  // joints that are ancestors of all landmarks, e.g. the root translation).
  const std::vector<bool>& uniform_dofs() const { return uniform_dofs_; }

  // dP_m / d dof for entry e (3-vector), from the posed skeleton and the landmark's position.
  Eigen::Vector3d Column(int e, const std::vector<RigidTransformd>& world_from_joint,
                         const Eigen::Vector3d& landmark_in_world) const {
    const Entry& entry = entries_[e];
    Eigen::Vector3d column = Eigen::Vector3d::Zero();
    for (int k = entry.first_term; k < entry.first_term + entry.num_terms; ++k) {
      const Term& term = terms_[k];
      const RigidTransformd& joint = world_from_joint[term.joint];
      const Eigen::Vector3d axis = joint.rotation * axes_[term.joint];
      column +=
          term.revolute
              ? Eigen::Vector3d(term.weight * axis.cross(landmark_in_world - joint.translation))
              : Eigen::Vector3d(term.weight * axis);
    }
    return column;
  }

  // All pattern columns: (*columns).col(e) = Column(e, ...). Resized to 3 x NumEntries().
  void ComputeSparse(const std::vector<RigidTransformd>& world_from_joint,
                     const std::vector<Eigen::Vector3d>& landmarks_in_world,
                     Eigen::Matrix3Xd* columns) const;

  // Dense Jacobian, column-major (Eigen's default) 3M x D: rows 3m..3m+2 are dP_m / d dofs.
  // Only the pattern entries are written; when `jacobian` does not have the right size it is
  // resized and zeroed first, so keep reusing the same matrix (and do not write into it) to get
  // a zero-initialised matrix without paying for the zeroing again.
  void Compute(const std::vector<RigidTransformd>& world_from_joint,
               const std::vector<Eigen::Vector3d>& landmarks_in_world,
               Eigen::MatrixXd* jacobian) const;

 private:
  int num_dofs_ = 0;
  std::vector<Eigen::Vector3d> axes_;  // per joint, in the joint's frame
  std::vector<Entry> entries_;
  std::vector<Term> terms_;
  std::vector<int> entry_begin_;  // NumLandmarks() + 1
  std::vector<bool> uniform_dofs_;
};

}  // namespace deepcap
