// Unit dual quaternions for rigid motion and dual-quaternion skinning (Kavan et al. 2007),
// templated on the scalar. real = rotation q, dual = 0.5 * (0, t) * q.
#pragma once

#include <cmath>

#include "core/quaternion.h"
#include "core/rigid_transform.h"

namespace deepcap {

template <typename T>
struct DualQuaternion {
  Quaternion<T> real = QuaternionIdentity<T>();
  Quaternion<T> dual = Quaternion<T>::Zero();

  static DualQuaternion FromRigid(const RigidTransform<T>& transform) {
    DualQuaternion dq;
    dq.real = RotationMatrixToQuaternion<T>(transform.rotation);
    const Quaternion<T> t(T(0), transform.translation[0], transform.translation[1],
                          transform.translation[2]);
    dq.dual = QuaternionMultiply<T>(t, dq.real) * T(0.5);
    return dq;
  }

  // Translation t = 2 * dual * conj(real) for a unit dual quaternion.
  Vector3<T> Translation() const {
    const Quaternion<T> t = QuaternionMultiply<T>(dual, QuaternionConjugate<T>(real)) * T(2);
    return Vector3<T>(t[1], t[2], t[3]);
  }

  RigidTransform<T> ToRigid() const {
    return RigidTransform<T>(QuaternionToRotationMatrix<T>(real), Translation());
  }

  // Divides by |real| and removes the dual part's component along real, making it unit.
  void Normalize() {
    using std::sqrt;
    const T norm2 = real.squaredNorm();
    const T norm = sqrt(norm2);
    const T along = real.dot(dual) / norm2;
    dual = (dual - real * along) / norm;
    real = real / norm;
  }

  Vector3<T> TransformPoint(const Vector3<T>& x) const {
    return QuaternionRotatePoint<T>(real, x) + Translation();
  }
};

// Accumulates sum_i w_i dq_i with the antipodality fix: each dq_i is sign-flipped to the
// hemisphere of `reference` before adding. Call Normalize() on the result.
template <typename T>
void AccumulateDualQuaternion(const DualQuaternion<T>& dq, const T& weight,
                              const Quaternion<T>& reference, DualQuaternion<T>* sum) {
  const T w = dq.real.dot(reference) < T(0) ? -weight : weight;
  sum->real += w * dq.real;
  sum->dual += w * dq.dual;
}

}  // namespace deepcap
