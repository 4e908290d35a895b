#include "model/character.h"

#include "core/error.h"

namespace deepcap {

void Character::Validate() const {
  const std::string where = source_path.empty() ? std::string("character") : source_path;
  if (skin.NumVertices() != mesh.NumVertices())
    throw Error(where + ": skin has " + std::to_string(skin.NumVertices()) + " vertices, mesh " +
                std::to_string(mesh.NumVertices()));
  if (rest_dofs.size() != skeleton.NumDofs())
    throw Error(where + ": rest pose has " + std::to_string(rest_dofs.size()) + " dofs, skeleton " +
                std::to_string(skeleton.NumDofs()));
  if (!vertex_rigidity.empty() && static_cast<int>(vertex_rigidity.size()) != mesh.NumVertices())
    throw Error(where + ": rigidity has " + std::to_string(vertex_rigidity.size()) +
                " vertices, mesh " + std::to_string(mesh.NumVertices()));
  for (int b = 0; b < skin.NumBones(); ++b) {
    if (skin.bone_joint[b] < 0 || skin.bone_joint[b] >= skeleton.NumJoints())
      throw Error(where + ": skin bone '" + skin.bone_names[b] + "' has no joint");
  }
}

}  // namespace deepcap
