// The synthetic studio's camera rig: two rings of cameras around a capture volume, all looking at
// its centre, laid out like the multi-view studios of DeepCap (14 cameras, 1285 x 940 pixels).
// World frame: y up, the floor at y = 0, millimetres.
#pragma once

#include <Eigen/Core>

#include "model/camera.h"

namespace deepcap {

struct StudioRigOptions {
  int num_cameras = 14;
  // Centre of the capture volume (mm); every camera looks at it. The default is the middle of a
  // 1.8 m person standing at the origin.
  Eigen::Vector3d target_in_world = Eigen::Vector3d(0.0, 900.0, 0.0);
  double radius_mm = 3500.0;  // horizontal distance of every camera from the target
  // Camera heights above the floor (y = 0) of the two rings: even-numbered cameras on the low
  // ring, odd-numbered ones on the high ring (one below the subject's waist, one above its head).
  double low_height_mm = 700.0;
  double high_height_mm = 2300.0;
  int width = 1285, height = 940;   // pixels
  double fx = 1450.0, fy = 1452.0;  // pixels, a studio-like field of view (about 48 x 36 deg)
  // Principal point = image centre ((width - 1) / 2, (height - 1) / 2) plus these offsets, so
  // code that assumes a centred principal point is caught by tests.
  double cx_offset_px = 1.7, cy_offset_px = -2.3;
  double k1 = 0.0, k2 = 0.0;  // radial distortion
};

// Cameras "cam00", "cam01", ... alternating between the low and high rings; each ring's cameras
// are evenly spread in azimuth (azimuth 0 on +z from the target, growing towards +x) and the high
// ring is turned by half a step, so that together they cover the azimuth evenly.
Rig MakeStudioRig(const StudioRigOptions& options = {});

// Camera at `eye` looking at `target` (which projects to (cx, cy)); image y points along the
// component of -`up` orthogonal to the viewing direction (OpenCV axes: x right, y down, z forward).
// Distortion zero. `eye` must differ from `target` and the viewing direction must not be
// parallel to `up`.
Camera LookAtCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                    const Eigen::Vector3d& up, int width, int height, double fx, double fy,
                    double cx, double cy);

}  // namespace deepcap
