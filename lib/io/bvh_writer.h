// Writes a BVH file (Biovision hierarchy) from per-frame poses of an ExportSkeleton, for Blender,
// MotionBuilder and other animation tools:
//   - one JOINT per export joint, named after its skeleton joint (io/export_skeleton.h); leaves
//     end in a zero-length End Site;
//   - OFFSETs are the bones as the frames have them (the first frame's, which every frame must
//     match), turned to the character's rest pose, where all rotations are zero, in the world's
//     axes; the ROOT's OFFSET is zero and its position channels hold its world position;
//   - every joint has CHANNELS Zrotation Yrotation Xrotation (the ROOT Xposition Yposition
//     Zposition first): the local rotation relative to the parent is Rz(z) * Ry(y) * Rx(x), in
//     degrees (x acts on a vector first: Blender's "XYZ Euler"), unwrapped from frame to frame
//     so no angle jumps by 360 degrees;
//   - numbers in fixed point: positions to 1e-4 mm, angles to 1e-6 degrees.
// BVH offsets are fixed, so a pose whose bones change length between frames (a DOF moving a
// prismatic joint inside the body) cannot be written: Error naming the joint.
#pragma once

#include <string>
#include <vector>

#include "core/rigid_transform.h"
#include "io/export_skeleton.h"

namespace deepcap {

struct BvhWriteOptions {
  double mm_per_unit = 1.0;    // 1: millimetres, 10: centimetres, 1000: metres
  double frame_time_s = 0.04;  // the MOTION section's "Frame Time:"
  // How far (mm) a bone's offset may differ between frames before the pose cannot be written.
  double offset_tolerance_mm = 1e-3;
};

struct BvhWriteReport {
  int joints = 0;
  int frames = 0;
  double max_offset_change_mm = 0.0;  // the largest change of a bone's offset over the frames
};

// `poses[f]` is ExportSkeleton::Pose of frame f (world mm). Throws Error naming `path` for no
// frames, several roots, or bones changing length; writes atomically.
BvhWriteReport WriteBvh(const std::string& path, const ExportSkeleton& skeleton,
                        const std::vector<std::vector<RigidTransformd>>& poses,
                        const BvhWriteOptions& options = {});

// The BVH channel values of a local rotation: (z, y, x) in radians with R = Rz(z) Ry(y) Rx(x),
// the one of the two solutions (each angle shifted by whole turns) closest to `previous`.
Eigen::Vector3d BvhEulerZYX(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& previous);

}  // namespace deepcap
