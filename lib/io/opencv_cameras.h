// EasyMocap / OpenCV FileStorage camera files: intri.yml (names, K_<cam>, dist_<cam>) and
// extri.yml (R_<cam> Rodrigues, Rot_<cam>, T_<cam>), X_cam = R X_world + T. EasyMocap stores T
// in metres; `mm_per_unit` converts (default 1000).
#pragma once

#include <string>

#include "model/camera.h"

namespace deepcap {

// Reads the cameras listed under "names" (intri.yml, else extri.yml). dist_<cam> is k1 k2 p1 p2
// [k3 ...]: Camera keeps k1, k2 and the rest is ignored with a warning on stderr when non-zero.
// H_<cam>/W_<cam> (optional) give the image size. Rot_<cam> is used when present, else the
// Rodrigues vector R_<cam>. A missing key throws Error "FILE: expected key 'K_<cam>'".
Rig ReadOpenCvCameras(const std::string& intri_path, const std::string& extri_path,
                      double mm_per_unit = 1000.0);
// Writes both files (names, K, dist = k1 k2 0 0 0, H/W when known; R Rodrigues, Rot, T) through
// temporary .yml files renamed on success.
void WriteOpenCvCameras(const std::string& intri_path, const std::string& extri_path,
                        const Rig& rig, double mm_per_unit = 1000.0);

}  // namespace deepcap
