// EasyMocap / OpenCV FileStorage camera files: intri.yml (names, K_<cam>, dist_<cam>) and
// extri.yml (R_<cam> Rodrigues, Rot_<cam>, T_<cam>), X_cam = R X_world + T. EasyMocap stores T
// in metres; `mm_per_unit` converts (default 1000).
#pragma once

#include <string>

#include "model/camera.h"

namespace deepcap {

// Reads the cameras that both files list under "names" (one file without "names" lists all), in
// intri.yml's order; the others are named in a warning on stderr. K_<cam> is [fx s cx, 0 fy cy,
// 0 0 1] in pixels with fx, fy > 0; dist_<cam> OpenCV's k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4
// [tx ty]]]], each within +-1e6; non-zero thin-prism or tilt terms are an Error. H_<cam>/W_<cam>
// (optional, non-negative integers) give the image size in pixels. Rot_<cam> (3x3, a rotation to
// 1e-4) is used when present, else the Rodrigues vector R_<cam> (radians); T_<cam> is in file
// units. The files are read by ReadOpenCvYaml (io/opencv_yaml.h, the subset
// cv::FileStorage writes), not by OpenCV. A missing key throws Error "FILE: expected key
// 'K_<cam>'"; syntax errors and values of the wrong kind name the line.
Rig ReadOpenCvCameras(const std::string& intri_path, const std::string& extri_path,
                      double mm_per_unit = 1000.0);
// Writes both files (names, K, dist = k1 k2 p1 p2 k3 [k4 k5 k6], H/W when known; R Rodrigues, Rot,
// T) through temporary .yml files renamed on success.
void WriteOpenCvCameras(const std::string& intri_path, const std::string& extri_path,
                        const Rig& rig, double mm_per_unit = 1000.0);

}  // namespace deepcap
