// A world point from its detections in several calibrated cameras: linear least squares over
// the rays' normalised, undistorted coordinates (each camera's two equations weighted by its
// confidence), the point the multi-view detections of a landmark agree on.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/camera.h"

namespace deepcap {

// detections[c]: x px, y px, confidence in rig.cameras[c] (one per camera). Cameras with a
// confidence at or below `min_confidence` are left out; false when fewer than two are left,
// their rays are parallel, or the point lies behind all but one of them.
bool TriangulateDetections(const Rig& rig, const std::vector<Eigen::Vector3d>& detections,
                           double min_confidence, Eigen::Vector3d* point_in_world);

}  // namespace deepcap
