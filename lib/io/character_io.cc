#include "io/character_io.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "core/text_file.h"
#include "io/assimp_character.h"
#include "io/landmarks_io.h"
#include "io/mesh_io.h"
#include "io/skeletool_motion.h"
#include "io/skeletool_skeleton.h"
#include "io/skeletool_skin.h"
#include "model/kinematics.h"
#include "model/rigidity.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

std::string Lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Mean distance from each point to its closest mesh vertex.
double MeanDistanceToMesh(const std::vector<Eigen::Vector3d>& points, const Mesh& mesh) {
  if (points.empty() || mesh.vertices.empty()) return 0.0;
  double total = 0.0;
  for (const Eigen::Vector3d& p : points) {
    double best = std::numeric_limits<double>::max();
    for (const Eigen::Vector3d& v : mesh.vertices) best = std::min(best, (v - p).squaredNorm());
    total += std::sqrt(best);
  }
  return total / points.size();
}

void AttachLandmarks(const std::string& character_path, const CharacterOptions& options,
                     Character* character) {
  const std::string path = options.landmarks_path.empty() ? DefaultLandmarksPath(character_path)
                                                          : options.landmarks_path;
  if (!path.empty())
    character->landmarks = ReadLandmarks(path, character->skeleton, &character->rest_dofs);
}

}  // namespace

std::string DefaultLandmarksPath(const std::string& character_path) {
  const fs::path p(character_path);
  const std::string stem = p.stem().string();
  const fs::path in_project =
      fs::path(DEEPCAP_SOURCE_DIR) / "datasets" / "characters" / (stem + ".landmarks.json");
  if (fs::exists(in_project)) return in_project.string();
  fs::path beside = p;
  beside.replace_extension(".landmarks.json");
  if (fs::exists(beside)) return beside.string();
  return "";
}

MarkerConvention ResolveMarkerConvention(Skeleton* skeleton, const Eigen::VectorXd& rest_dofs,
                                         const Mesh& mesh, MarkerConvention requested) {
  // "Global" offsets are world positions in the skeleton's definition pose (all DOFs zero);
  // converted to joint-local they follow the joints into the rest pose.
  std::vector<RigidTransformd> zero_pose, rest_pose;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(skeleton->NumDofs());
  ComputeWorldFromJoint(*skeleton, zero.data(), &zero_pose);
  ComputeWorldFromJoint(*skeleton, rest_dofs.data(), &rest_pose);
  std::vector<Marker> as_global = skeleton->markers;
  for (Marker& marker : as_global)
    marker.offset = zero_pose[marker.joint].Inverse() * marker.offset;
  MarkerConvention chosen = requested;
  if (chosen == MarkerConvention::kAuto) {
    std::vector<Eigen::Vector3d> local_at_rest, global_at_rest;
    MarkerPositions(*skeleton, rest_pose, &local_at_rest);
    for (const Marker& marker : as_global)
      global_at_rest.push_back(rest_pose[marker.joint] * marker.offset);
    chosen = MeanDistanceToMesh(global_at_rest, mesh) < MeanDistanceToMesh(local_at_rest, mesh)
                 ? MarkerConvention::kRestGlobal
                 : MarkerConvention::kParentLocal;
  }
  if (chosen == MarkerConvention::kRestGlobal) skeleton->markers = std::move(as_global);
  return chosen;
}

std::vector<double> ReadSegmentationRigidity(const std::string& path, int expected_vertices) {
  TextFile file(path);
  std::vector<double> rigidity;
  rigidity.reserve(expected_vertices > 0 ? expected_vertices : 0);
  std::vector<std::string_view> tokens;
  while (file.NextTokens(&tokens)) {
    if (tokens.size() != 1) file.Fail("one segmentation label per line", tokens[1]);
    const int label = file.ParseInt(tokens[0], "segmentation label");
    const double value = RigidityOfLabel(label);
    if (value < 0)
      file.Fail("a label in [0, " + std::to_string(kMaxSegmentationLabel) + "]", tokens[0]);
    rigidity.push_back(value);
  }
  if (expected_vertices >= 0 && static_cast<int>(rigidity.size()) != expected_vertices)
    ThrowFileError(path, file.line_number(),
                   std::to_string(expected_vertices) + " labels (one per vertex)",
                   std::to_string(rigidity.size()) + " labels");
  return rigidity;
}

Character ReadSkeletoolCharacter(const std::string& path, const CharacterOptions& options) {
  TextFile file(path);
  std::vector<std::string_view> tokens;
  if (!file.NextTokens(&tokens) || Lowercase(std::string(tokens[0])) != "skeletool")
    file.Fail("header 'skeletool character file v1.0'", tokens.empty() ? "" : tokens[0]);
  const fs::path dir = fs::path(path).parent_path();
  std::string skeleton_path, mesh_path, skin_path, pose_path;
  struct Entry {
    std::string keyword, written;
    int line;
  };
  std::vector<Entry> entries;
  while (file.NextTokens(&tokens)) {
    const std::string keyword(tokens[0]);
    std::string* target = keyword == "skeleton" ? &skeleton_path
                          : keyword == "mesh"   ? &mesh_path
                          : keyword == "skin"   ? &skin_path
                          : keyword == "pose"   ? &pose_path
                                                : nullptr;
    if (!target) file.Fail("one of the keywords skeleton, mesh, skin, pose", tokens[0]);
    file.RequireTokens(&tokens, "a path after '" + keyword + "'");
    *target = (dir / std::string(tokens[0])).string();
    entries.push_back({keyword, std::string(tokens[0]), file.line_number()});
  }
  if (skeleton_path.empty() || mesh_path.empty() || skin_path.empty())
    ThrowFileError(path, file.line_number(), "skeleton, mesh and skin entries");
  // A file that is not there is this file's error, at the line that names it (the readers below
  // would only name the missing file).
  for (const Entry& entry : entries) {
    std::error_code error;
    if (!fs::is_regular_file(dir / entry.written, error))
      ThrowFileError(path, entry.line,
                     "a " + entry.keyword + " file that exists (relative to the .character file)",
                     entry.written);
  }

  Character character;
  character.source_path = path;
  character.skeleton = ReadSkeletoolSkeleton(skeleton_path);
  character.mesh = ReadMesh(mesh_path);
  character.skin = ReadSkeletoolSkin(skin_path, character.skeleton, character.mesh.NumVertices());
  character.rest_dofs = Eigen::VectorXd::Zero(character.skeleton.NumDofs());
  if (!pose_path.empty()) {
    const Motion pose = ReadSkeletoolMotion(pose_path, character.skeleton.NumDofs());
    if (pose.NumFrames() == 0)
      throw Error(pose_path + ": expected at least one frame (the rest pose)");
    character.rest_dofs = pose.frames[0];
  }
  ResolveMarkerConvention(&character.skeleton, character.rest_dofs, character.mesh,
                          options.marker_convention);
  std::string segmentation = options.segmentation_path;
  if (segmentation.empty() && fs::exists(dir / "segmentation.txt"))
    segmentation = (dir / "segmentation.txt").string();
  if (!segmentation.empty())
    character.vertex_rigidity =
        ReadSegmentationRigidity(segmentation, character.mesh.NumVertices());
  AttachLandmarks(path, options, &character);
  character.Validate();
  return character;
}

Character LoadCharacter(const std::string& path, const CharacterOptions& options) {
  if (!fs::exists(path)) throw Error(path + ": character file not found");
  if (Lowercase(fs::path(path).extension().string()) == ".character")
    return ReadSkeletoolCharacter(path, options);
  Character character = ReadAssimpCharacter(path);
  if (!options.segmentation_path.empty())
    character.vertex_rigidity =
        ReadSegmentationRigidity(options.segmentation_path, character.mesh.NumVertices());
  AttachLandmarks(path, options, &character);
  character.Validate();
  return character;
}

}  // namespace deepcap
