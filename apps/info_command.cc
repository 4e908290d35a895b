// deepcap info --character=PATH: the character's statistics as JSON.
#include <nlohmann/json.hpp>

#include <cstdio>

#include "apps/commands.h"

namespace deepcap {

int RunInfo() {
  const Character character = LoadCharacterFromFlags();
  const Eigen::AlignedBox3d box = character.mesh.Bounds();
  nlohmann::json info;
  info["vertices"] = character.mesh.NumVertices();
  info["faces"] = character.mesh.NumFaces();
  info["joints"] = character.skeleton.NumJoints();
  info["dofs"] = character.skeleton.NumDofs();
  info["markers"] = character.skeleton.NumMarkers();
  info["landmarks"] = character.landmarks.Size();
  info["skin_bones"] = character.skin.NumBones();
  info["max_influences"] = character.skin.MaxInfluences();
  info["height_mm"] = box.isEmpty() ? 0.0 : box.sizes()[1];
  std::printf("%s\n", info.dump(1).c_str());
  return 0;
}

}  // namespace deepcap
