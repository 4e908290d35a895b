#include "model/triangulation.h"

#include <Eigen/Dense>

namespace deepcap {

bool TriangulateDetections(const Rig& rig, const std::vector<Eigen::Vector3d>& detections,
                           double min_confidence, Eigen::Vector3d* point_in_world) {
  // Per camera, x = X/Z and y = Y/Z of the camera-frame point R p + t: (x r3 - r1) p = t1 - x t3.
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  int used = 0;
  for (size_t c = 0; c < rig.cameras.size() && c < detections.size(); ++c) {
    const double w = detections[c].z();
    if (!(w > min_confidence)) continue;
    const Camera& camera = rig.cameras[c];
    const Eigen::Vector2d n = camera.Unproject(detections[c].head<2>());
    const Eigen::Matrix3d& r = camera.cam_from_world.rotation;
    const Eigen::Vector3d& t = camera.cam_from_world.translation;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d row = n[k] * r.row(2).transpose() - r.row(k).transpose();
      const double b = t[k] - n[k] * t[2];
      normal += w * w * row * row.transpose();
      rhs += w * w * b * row;
    }
    ++used;
  }
  if (used < 2) return false;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(normal);
  if (!(eigen.eigenvalues()[0] > 1e-12 * eigen.eigenvalues()[2])) return false;
  const Eigen::Vector3d p = ldlt.solve(rhs);
  int in_front = 0;
  for (size_t c = 0; c < rig.cameras.size() && c < detections.size(); ++c)
    in_front += detections[c].z() > min_confidence && rig.cameras[c].Depth(p) > 0;
  if (in_front < 2) return false;
  *point_in_world = p;
  return true;
}

}  // namespace deepcap
