// deepcap pose --character=PATH --motion=PATH [--frames=...] [--joints_out=F.json]
//              [--markers_out=F.json] [--landmarks_out=F.json]
//              [--graph=GRAPH] [--deformation=FILE] [--mesh_out=DIR] [--meshes_out=FILE.meshes]
// Poses a character (or, for a BVH without --character, the BVH's own skeleton) and writes
// {"<frame>": {"<name>": [x, y, z]}} in world millimetres. Meshes are the template skinned by
// dual quaternions, or, with --graph, the deformation layer (Eq. 9-10) with the per-frame A, T
// of --deformation (io/deformation_io.h; frames without an entry are undeformed).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "apps/commands.h"
#include "core/error.h"
#include "core/frame_selection.h"
#include "io/assimp_character.h"
#include "io/bvh.h"
#include "io/deformation_io.h"
#include "io/graph_io.h"
#include "io/mesh_frames.h"
#include "io/points_json.h"
#include "io/retarget.h"
#include "io/skeletool_meshes.h"
#include "io/skeletool_motion.h"
#include "layers/deformation_layer.h"
#include "layers/posed_surface.h"
#include "model/kinematics.h"

DEFINE_string(motion, "",
              "motion: a Skeletool .motion, a .bvh, or the character's own assimp file");
DEFINE_string(frames, "",
              "frames: empty (all), 800,810 or a:b[:step] (b exclusive). On a sequence or a "
              "prediction (mvbl, train, infer, adapt, check-labels, key, import, render, export) "
              "by frame number, as sequence.json and the file names number them (an unknown "
              "number is an error listing the valid ones); on a motion (pose, synth) by motion "
              "index, which becomes the frame number");
DEFINE_string(joints_out, "", "write joint positions (JSON)");
DEFINE_string(markers_out, "", "write marker positions (JSON)");
DEFINE_string(landmarks_out, "", "write landmark positions (JSON)");
DEFINE_string(graph, "",
              "embedded graph (deepcap build-graph) for the deformation layer; mvbl: default the "
              "sequence's (sequence.json \"graph\"), else 500 nodes built from the template");
DEFINE_string(deformation, "", "per-frame node rotations A and translations T (JSON)");
DEFINE_string(mesh_out, "", "folder for one posed mesh per frame (<frame:06d>.obj or .ply)");
DEFINE_string(mesh_format, "obj", "format of --mesh_out meshes: obj (keeps UVs) or ply");
DEFINE_string(meshes_out, "", "write all posed meshes as a Skeletool .meshes file");
DEFINE_string(mean_pose_of, "",
              "a .motion of the same character: every DOF but the root chain's (the global "
              "translation and rotation) is replaced by its mean over that motion's frames "
              "(the mean-pose floor of a monocular evaluation)");
DEFINE_string(skinning, "dqs", "skinning without a graph: dqs or lbs");

DECLARE_string(retarget_map);

namespace deepcap {
namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

int RunPose() {
  if (FLAGS_motion.empty()) throw Error("--motion: expected a path");
  const std::string motion_ext = Extension(FLAGS_motion);
  std::optional<Character> character;
  Skeleton skeleton;
  Motion motion;
  if (!FLAGS_character.empty()) {
    character = LoadCharacterFromFlags();
    skeleton = character->skeleton;
    if (motion_ext == ".motion") {
      motion = ReadSkeletoolMotion(FLAGS_motion, skeleton.NumDofs());
    } else if (motion_ext == ".bvh") {
      // Retargeted with the shipped map its joint names select (CMU, Vicon/MotionBuilder,
      // Mixamo), or --retarget_map.
      std::string map_used;
      motion = RetargetBvhFile(FLAGS_motion, *character, FLAGS_retarget_map, &map_used);
      std::fprintf(stderr, "pose: %s retargeted with %s\n", FLAGS_motion.c_str(), map_used.c_str());
    } else {
      motion = ReadAssimpAnimation(FLAGS_motion, *character);
    }
  } else if (motion_ext == ".bvh") {
    Bvh bvh = ReadBvh(FLAGS_motion);
    skeleton = std::move(bvh.skeleton);
    motion = std::move(bvh.motion);
  } else {
    throw Error("--character: expected a path (only a .bvh motion poses without a character)");
  }
  if (!FLAGS_mean_pose_of.empty()) {
    if (!character) throw Error("--mean_pose_of: expected --character too");
    const Motion source = ReadSkeletoolMotion(FLAGS_mean_pose_of, skeleton.NumDofs());
    if (source.frames.empty()) throw Error(FLAGS_mean_pose_of + ": expected at least one frame");
    motion = WithMeanPose(motion, MeanDofs(source), RootChainDofs(skeleton));
  }
  const std::vector<int> frames = ParseFrameSelection(FLAGS_frames, motion.NumFrames());
  const bool want_meshes = !FLAGS_mesh_out.empty() || !FLAGS_meshes_out.empty();
  if ((want_meshes || !FLAGS_graph.empty()) && !character)
    throw Error("--mesh_out/--meshes_out/--graph: meshes need --character");
  if (!FLAGS_deformation.empty() && FLAGS_graph.empty())
    throw Error("--deformation: expected --graph too (A and T act on graph nodes)");
  const MeshFrameFormat mesh_format = ParseMeshFrameFormat(FLAGS_mesh_format, "--mesh_format");
  if (FLAGS_skinning != "dqs" && FLAGS_skinning != "lbs")
    throw Error("--skinning: expected dqs or lbs, found '" + FLAGS_skinning + "'");
  EmbeddedGraph graph;
  DeformationSequence deformation;
  std::optional<DeformationLayer> layer;
  if (!FLAGS_graph.empty()) {
    graph = ReadEmbeddedGraph(FLAGS_graph, character->mesh.NumVertices());
    layer.emplace(*character, graph);
    if (!FLAGS_deformation.empty())
      deformation = ReadDeformation(FLAGS_deformation, graph.NumNodes());
  }
  MeshSequence meshes;
  const SkinningMethod skinning =
      FLAGS_skinning == "dqs" ? SkinningMethod::kDualQuaternion : SkinningMethod::kLinearBlend;

  FramePoints joints, markers, landmarks;
  std::vector<RigidTransformd> world_from_joint;
  std::vector<Eigen::Vector3d> points;
  const auto start = std::chrono::steady_clock::now();
  for (int f : frames) {
    ComputeWorldFromJoint(skeleton, motion.frames[f].data(), &world_from_joint);
    // Outputs are keyed by the motion's own frame numbers (its indices when it has none).
    const int id = f < static_cast<int>(motion.frame_ids.size()) ? motion.frame_ids[f] : f;
    NamedPoints& j = joints[id];
    for (int k = 0; k < skeleton.NumJoints(); ++k)
      j.emplace_back(skeleton.joints[k].name, world_from_joint[k].translation);
    MarkerPositions(skeleton, world_from_joint, &points);
    NamedPoints& m = markers[id];
    for (int k = 0; k < skeleton.NumMarkers(); ++k)
      m.emplace_back(skeleton.markers[k].name, points[k]);
    if (character) {
      LandmarkPositions(skeleton, character->landmarks, world_from_joint, &points);
      NamedPoints& l = landmarks[id];
      for (int k = 0; k < character->landmarks.Size(); ++k)
        l.emplace_back(character->landmarks.landmarks[k].name, points[k]);
    }
    if (!want_meshes) continue;
    std::vector<double> node_euler, node_translation;  // a frame without an entry: undeformed
    if (const auto it = deformation.frames.find(id); it != deformation.frames.end()) {
      const NodeDeformation& d = it->second;
      node_euler.assign(d.euler.data(), d.euler.data() + d.euler.size());
      node_translation.assign(d.translation.data(), d.translation.data() + d.translation.size());
    }
    std::vector<Eigen::Vector3d> posed =
        PosedSurface(*character, layer ? &*layer : nullptr, motion.frames[f],
                     Eigen::Vector3d::Zero(), node_euler, node_translation, skinning);
    if (!FLAGS_mesh_out.empty())
      WriteMeshFrame(FLAGS_mesh_out, id, mesh_format, character->mesh, posed);
    if (!FLAGS_meshes_out.empty()) {
      meshes.frame_ids.push_back(id);
      meshes.frames.push_back(std::move(posed));
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!FLAGS_joints_out.empty()) WriteFramePoints(FLAGS_joints_out, joints);
  if (!FLAGS_markers_out.empty()) WriteFramePoints(FLAGS_markers_out, markers);
  if (!FLAGS_landmarks_out.empty()) {
    if (!character) throw Error("--landmarks_out: landmarks need --character");
    WriteFramePoints(FLAGS_landmarks_out, landmarks);
  }
  if (!FLAGS_meshes_out.empty()) WriteSkeletoolMeshes(FLAGS_meshes_out, meshes);

  std::printf("posed %zu of %d frames (%d joints, %d markers, %d landmarks) in %.3f ms\n",
              frames.size(), motion.NumFrames(), skeleton.NumJoints(), skeleton.NumMarkers(),
              character ? character->landmarks.Size() : 0, seconds * 1e3);
  // A short table of where the body is: the lowest and highest joint per frame.
  const size_t shown = std::min<size_t>(frames.size(), 5);
  // The root's position: the first revolute joint, past the root's translation chain.
  int root_joint = 0;
  while (root_joint + 1 < skeleton.NumJoints() &&
         skeleton.joints[root_joint].type == JointType::kPrismatic)
    ++root_joint;
  std::printf("%8s %28s %10s %10s\n", "frame", "root (mm)", "min y", "max y");
  for (size_t i = 0; i < shown; ++i) {
    const int id = frames[i] < static_cast<int>(motion.frame_ids.size())
                       ? motion.frame_ids[frames[i]]
                       : frames[i];
    const NamedPoints& j = joints[id];
    double lo = 1e300, hi = -1e300;
    for (size_t k = root_joint; k < j.size(); ++k) {  // the translation chain is not the body
      lo = std::min(lo, j[k].second[1]);
      hi = std::max(hi, j[k].second[1]);
    }
    const Eigen::Vector3d& root = j[root_joint].second;
    std::printf("%8d %9.1f %9.1f %9.1f %10.1f %10.1f\n", id, root[0], root[1], root[2], lo, hi);
  }
  return 0;
}

}  // namespace deepcap
