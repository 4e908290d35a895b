// A prediction folder as `deepcap mvbl`, `merge` and `infer` write it, or a sequence's gt/
// folder, read as world motion: each writer places the skeleton in the world its own way.
//   mvbl, merge  report.json {"frames": {"<frame>": {"translation_mm": t}}}:
//                world = FK(dofs) + t (the DOFs' root translation stays at its rest value)
//   infer        report.json {"format": "deepcap infer v1", "world_from_model_rotation": W,
//                "frames": {"<frame>": {"translation": t}}}: world = W FK(dofs) + t (the DOFs'
//                root rotation is relative to the input camera)
//   gt/          no report.json, the sequence's sequence.json in the folder above:
//                world = FK(dofs)
// meshes.meshes holds the world surface (mm) of the same frames in every case.
#pragma once

#include <string>
#include <vector>

#include "core/rigid_transform.h"
#include "io/skeletool_meshes.h"
#include "model/motion.h"

namespace deepcap {

struct PredictionMotion {
  std::string kind;  // "mvbl", "infer" or "ground truth"
  Motion motion;     // DIR/motion.motion as read
  // Per motion frame: world_from_joint = world_from_model * FK(dofs).
  std::vector<RigidTransformd> world_from_model;
  // The sequence's frame rate when the folder says which sequence it is (gt/: the sequence.json
  // above it; infer: the report's "dataset"); 0 when unknown.
  double fps = 0.0;
};

// Throws Error naming the file: no motion.motion, a DOF count other than `num_dofs`, a report
// without an entry (or a malformed one) for a motion frame, or a folder that is neither a
// prediction (report.json) nor a sequence's gt/ folder.
PredictionMotion ReadPredictionMotion(const std::string& dir, int num_dofs);

// DIR/meshes.meshes; throws Error naming it unless it holds `num_vertices` vertices per frame for
// exactly the motion's frames in the motion's order.
MeshSequence ReadPredictionMeshes(const std::string& dir, const Motion& motion, int num_vertices);

}  // namespace deepcap
