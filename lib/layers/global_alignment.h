// The paper's global alignment layer (Eq. 3-5): the translation t that brings the rotated
// landmarks x_m (= R_c'^T P_c',m; in MVBL the posed landmarks without their translation) closest
// to the rays from the camera centres o_c through their detections, in closed form:
//   minimise  sum_c,m sigma_cm || (x_m + t - o_c) x d_cm ||^2                     (Eq. 3)
//   t = W^-1 sum_c,m sigma_cm (I - D_cm)(o_c - x_m),  W = sum_c,m sigma_cm (I - D_cm)
// with D = d d^T. ||v x d||^2 = v^T (I - D) v for a unit d, so this is the exact minimiser. The
// paper's W (Eq. 5) omits sigma; weighting W too is what makes t the minimiser of Eq. 3, and the
// two agree when every sigma is 0 or 1.
// Since W does not depend on x, t is affine in x: t = c + sum_m G_m x_m with the constant
// Jacobians G_m = dt/dx_m = -W^-1 sum_c sigma_cm (I - D_cm), precomputed here.
// Near-singular W (rays from a single camera through a single point, or no rays at all): when
// its smallest eigenvalue is below 1e-5 times its largest (or W is zero), 1e-5 is added to its
// diagonal, as the original does; regularized() tells.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rotation.h"
#include "model/camera.h"

namespace deepcap {

struct AlignmentRay {
  int landmark = -1;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      // camera centre, world mm
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit, world
  double weight = 0.0;                                   // sigma; 0 = unused
};

// Relative eigenvalue threshold and the diagonal added below it.
constexpr double kAlignmentSingularThreshold = 1e-5;
constexpr double kAlignmentRegularization = 1e-5;

class GlobalAlignment {
 public:
  GlobalAlignment() = default;
  GlobalAlignment(int num_landmarks, const std::vector<AlignmentRay>& rays);

  // Rays through the detections keypoints[c][m] = (x px, y px, confidence) of every camera of the
  // rig; a confidence below min_confidence (the paper's 0.4) or a non-finite detection counts as
  // missing.
  static GlobalAlignment FromDetections(const Rig& rig,
                                        const std::vector<std::vector<Eigen::Vector3d>>& keypoints,
                                        int num_landmarks, double min_confidence);
  // The same in place, reusing this object's storage (no allocation once sized): for a reused
  // loss re-targeted to another sample's detections.
  void Reset(const Rig& rig, const std::vector<std::vector<Eigen::Vector3d>>& keypoints,
             int num_landmarks, double min_confidence);

  int NumLandmarks() const { return static_cast<int>(jacobians_.size()); }
  const std::vector<AlignmentRay>& rays() const { return rays_; }
  // W as used (with the regularisation when it was added).
  const Eigen::Matrix3d& W() const { return w_; }
  bool regularized() const { return regularized_; }
  // Whether some ray of landmark m has a non-zero weight (else G_m = 0).
  bool Uses(int m) const { return used_[m]; }
  // G_m = dt / dx_m (3 x 3).
  const Eigen::Matrix3d& TranslationJacobian(int m) const { return jacobians_[m]; }

  // t for the landmarks x (NumLandmarks() of them); T is double or ceres::Jet.
  template <typename T>
  Vector3<T> Translation(const Vector3<T>* x) const {
    Vector3<T> t = offset_.cast<T>();
    for (int m = 0; m < NumLandmarks(); ++m) {
      if (used_[m]) t += jacobians_[m].cast<T>() * x[m];
    }
    return t;
  }
  template <typename T>
  Vector3<T> Translation(const std::vector<Vector3<T>>& x) const {
    return Translation(x.data());
  }

  // The energy of Eq. 3 at translation t.
  template <typename T>
  T Energy(const Vector3<T>* x, const Vector3<T>& t) const {
    T energy = T(0);
    for (const AlignmentRay& ray : rays_) {
      if (ray.weight == 0.0) continue;
      const Vector3<T> v = x[ray.landmark] + t - ray.origin.cast<T>();
      energy += T(ray.weight) * v.cross(ray.direction.cast<T>()).squaredNorm();
    }
    return energy;
  }

 private:
  void Solve(int num_landmarks);  // W, G_m and the offset from rays_

  std::vector<AlignmentRay> rays_;
  std::vector<Eigen::Matrix3d> per_landmark_;  // A_m = sum_c sigma (I - D), scratch
  Eigen::Matrix3d w_ = Eigen::Matrix3d::Zero();
  bool regularized_ = false;
  std::vector<bool> used_;
  std::vector<Eigen::Matrix3d> jacobians_;            // G_m
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();  // c = W^-1 sum sigma (I - D) o
};

}  // namespace deepcap
