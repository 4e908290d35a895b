// Rigged character from an assimp scene: skeleton from the bone nodes, template at the rest pose
// by skinning bind-space vertices, parts merged and welded. See assimp_character.h.
#include "io/assimp_character.h"

#include <assimp/postprocess.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "core/error.h"
#include "io/assimp_scene.h"
#include "io/mesh_io.h"

namespace deepcap {
namespace {

// Validation first: assimp's later steps assert (abort) on indices past the vertex arrays.
constexpr unsigned kImportFlags =
    aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices;

// Refuses a non-finite or absurd position (kMaxMeshCoordinate, file units) of vertex `v` of
// part `m`: skinning would carry a nan into every posed mesh.
void CheckPosition(const std::string& path, const char* what, unsigned m, unsigned v,
                   const Eigen::Vector3d& p) {
  // allFinite first: Eigen's maxCoeff may skip a nan.
  if (p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxMeshCoordinate) return;
  throw Error(path + ": expected " + what + " finite and within +-1e7, found mesh " +
              std::to_string(m) + " vertex " + std::to_string(v) + " at (" + std::to_string(p.x()) +
              ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")");
}

struct SkeletonNode {
  const aiNode* node;
  std::string name;
  int parent;  // index into the node list, -1 for the first
};

// The bone nodes and their ancestors up to the bones' deepest common ancestor, parents first in
// the scene's child order.
std::vector<SkeletonNode> CollectSkeletonNodes(const aiScene* scene,
                                               const std::vector<const aiNode*>& bone_nodes) {
  std::vector<const aiNode*> common;  // root..common ancestor path
  std::unordered_set<const aiNode*> marked;
  for (size_t b = 0; b < bone_nodes.size(); ++b) {
    std::vector<const aiNode*> chain;
    for (const aiNode* n = bone_nodes[b]; n != nullptr; n = n->mParent) chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    if (b == 0) {
      common = chain;
    } else {
      size_t k = 0;
      while (k < common.size() && k < chain.size() && common[k] == chain[k]) ++k;
      common.resize(k);
    }
  }
  const aiNode* top = common.empty() ? scene->mRootNode : common.back();
  for (const aiNode* bone : bone_nodes) {
    for (const aiNode* n = bone; n != nullptr; n = n->mParent) {
      marked.insert(n);
      if (n == top) break;
    }
  }
  std::vector<SkeletonNode> nodes;
  // Depth-first from the common ancestor, keeping only marked nodes.
  std::vector<std::pair<const aiNode*, int>> stack = {{top, -1}};
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    const int index = static_cast<int>(nodes.size());
    std::string name = node->mName.C_Str();
    if (name.empty()) name = "node" + std::to_string(index);
    nodes.push_back({node, name, parent});
    for (unsigned c = node->mNumChildren; c-- > 0;) {
      if (marked.count(node->mChildren[c])) stack.push_back({node->mChildren[c], index});
    }
  }
  return nodes;
}

void AddJoint(Skeleton* skeleton, const std::string& name, JointType type, int parent,
              const Eigen::Vector3d& axis, const Eigen::Vector3d& offset,
              const Eigen::Matrix3d& orientation, double dof_weight, const std::string& dof_name) {
  Joint joint;
  joint.name = name;
  joint.type = type;
  joint.parent = parent;
  joint.axis = axis;
  joint.offset = offset;
  joint.orientation = orientation;
  skeleton->joints.push_back(joint);
  Dof dof;
  dof.name = dof_name;
  dof.joints.push_back({skeleton->NumJoints() - 1, dof_weight});
  skeleton->dofs.push_back(dof);
}

// Metres, centimetres or millimetres: whichever makes the figure closest to 1.75 m tall.
double GuessMmPerUnit(double height_in_units) {
  if (!(height_in_units > 0)) return 1000.0;
  double best = 1000.0, best_error = 1e300;
  for (double mm_per_unit : {1000.0, 10.0, 1.0}) {
    const double error = std::abs(std::log(height_in_units * mm_per_unit / 1750.0));
    if (error < best_error) {
      best_error = error;
      best = mm_per_unit;
    }
  }
  return best;
}

// Spatial hash welding: each vertex maps to the first earlier representative closer than
// `distance` (the nearest one when several are), or becomes a representative itself.
std::vector<int> Weld(const std::vector<Eigen::Vector3d>& points, double distance,
                      std::vector<int>* representatives) {
  std::vector<int> welded(points.size());
  representatives->clear();
  if (!(distance > 0)) {
    for (size_t i = 0; i < points.size(); ++i) {
      welded[i] = static_cast<int>(i);
      representatives->push_back(static_cast<int>(i));
    }
    return welded;
  }
  auto key = [](long long x, long long y, long long z) {
    return (x * 73856093LL) ^ (y * 19349663LL) ^ (z * 83492791LL);
  };
  std::unordered_map<long long, std::vector<int>> cells;  // cell -> welded vertex indices
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    const long long cx = static_cast<long long>(std::floor(p.x() / distance));
    const long long cy = static_cast<long long>(std::floor(p.y() / distance));
    const long long cz = static_cast<long long>(std::floor(p.z() / distance));
    int found = -1;
    double found_distance = distance;
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = cells.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells.end()) continue;
          for (int w : it->second) {
            const double d = (points[(*representatives)[w]] - p).norm();
            if (d < found_distance) {
              found_distance = d;
              found = w;
            }
          }
        }
      }
    }
    if (found < 0) {
      found = static_cast<int>(representatives->size());
      representatives->push_back(static_cast<int>(i));
      cells[key(cx, cy, cz)].push_back(found);
    }
    welded[i] = found;
  }
  return welded;
}

void IndexMeshNodes(const aiNode* node, std::vector<const aiNode*>* mesh_node) {
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    if ((*mesh_node)[node->mMeshes[i]] == nullptr) (*mesh_node)[node->mMeshes[i]] = node;
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) IndexMeshNodes(node->mChildren[c], mesh_node);
}

}  // namespace

Character ReadAssimpCharacter(const std::string& path, const AssimpCharacterOptions& options) {
  return ReadAssimpCharacter(path, options, nullptr);
}

Character ReadAssimpCharacter(const std::string& path, const AssimpCharacterOptions& options,
                              AssimpCharacterReport* report) {
  Assimp::Importer importer;
  const aiScene* scene = ImportScene(&importer, path, kImportFlags);

  // Bone nodes, each once.
  std::vector<const aiNode*> bone_nodes;
  std::unordered_set<std::string> bone_seen;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    for (unsigned b = 0; b < part->mNumBones; ++b) {
      const std::string name = part->mBones[b]->mName.C_Str();
      if (!bone_seen.insert(name).second) continue;
      const aiNode* node = scene->mRootNode->FindNode(part->mBones[b]->mName);
      if (node == nullptr)
        throw Error(path + ": expected a node for bone '" + name + "', found none");
      bone_nodes.push_back(node);
    }
  }
  if (bone_nodes.empty()) throw Error(path + ": expected a rigged mesh (bones), found none");

  const std::vector<SkeletonNode> nodes = CollectSkeletonNodes(scene, bone_nodes);
  std::unordered_map<const aiNode*, int> node_index;
  std::unordered_map<std::string, int> name_index;
  for (size_t n = 0; n < nodes.size(); ++n) {
    node_index[nodes[n].node] = static_cast<int>(n);
    if (!name_index.emplace(nodes[n].name, static_cast<int>(n)).second)
      throw Error(path + ": expected unique skeleton node names, found '" + nodes[n].name +
                  "' twice");
  }

  // Rest world matrices (file units) of the skeleton nodes.
  std::vector<Eigen::Matrix4d> world_from_node(nodes.size());
  for (size_t n = 0; n < nodes.size(); ++n) world_from_node[n] = WorldFromNode(nodes[n].node);

  // Raw vertices of all parts at the rest pose (file units) with their influences.
  std::vector<const aiNode*> mesh_node(scene->mNumMeshes, nullptr);
  IndexMeshNodes(scene->mRootNode, &mesh_node);
  std::vector<std::string> bone_names;  // skin bones, by skeleton node
  std::vector<int> bone_of_node(nodes.size(), -1);
  // Skin bones in skeleton order first, so the skin reads like the skeleton.
  for (size_t n = 0; n < nodes.size(); ++n) {
    if (bone_seen.count(nodes[n].name)) {
      bone_of_node[n] = static_cast<int>(bone_names.size());
      bone_names.push_back(nodes[n].name);
    }
  }
  auto bone_for_node = [&](int n) {
    if (bone_of_node[n] < 0) {
      bone_of_node[n] = static_cast<int>(bone_names.size());
      bone_names.push_back(nodes[n].name);
    }
    return bone_of_node[n];
  };

  std::vector<Eigen::Vector3d> raw_positions;
  std::vector<std::vector<std::pair<int, double>>> raw_influences;
  std::vector<Eigen::Vector2d> raw_texcoords;
  std::vector<Eigen::Vector3i> raw_faces;
  bool any_texcoords = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    any_texcoords |= scene->mMeshes[m]->HasTextureCoords(0);
  AssimpCharacterReport local_report;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int base = static_cast<int>(raw_positions.size());
    local_report.part_names.push_back(part->mName.C_Str());
    local_report.part_begin.push_back(base);
    std::vector<std::vector<std::pair<int, double>>> influences(part->mNumVertices);
    std::vector<Eigen::Matrix4d> skinning;  // per part bone: world_from_node(rest) * offset
    for (unsigned b = 0; b < part->mNumBones; ++b) {
      const aiBone* bone = part->mBones[b];
      const int n = name_index.at(bone->mName.C_Str());
      skinning.push_back(world_from_node[n] * ToEigen(bone->mOffsetMatrix));
      for (unsigned k = 0; k < bone->mNumWeights; ++k) {
        const aiVertexWeight& weight = bone->mWeights[k];
        if (weight.mVertexId >= part->mNumVertices)
          throw Error(path + ": bone '" + nodes[n].name + "' weights vertex " +
                      std::to_string(weight.mVertexId) + " of " +
                      std::to_string(part->mNumVertices));
        // A weight outside [0, 1] (a little slack for rounding) is a misread list, e.g. a
        // SkinWeights count one short shifts indices into the weights.
        if (!(weight.mWeight >= 0.0f && weight.mWeight <= 1.001f))
          throw Error(path + ": expected bone '" + nodes[n].name + "' weights in [0, 1], found " +
                      std::to_string(weight.mWeight) + " for vertex " +
                      std::to_string(weight.mVertexId));
        if (weight.mWeight > 0)
          influences[weight.mVertexId].push_back({static_cast<int>(b), weight.mWeight});
      }
    }
    // Vertices no bone moves follow the part's node, or its nearest skeleton ancestor.
    const aiNode* holder = mesh_node[m];
    int fallback_node = 0;
    for (const aiNode* n = holder; n != nullptr; n = n->mParent) {
      if (node_index.count(n)) {
        fallback_node = node_index[n];
        break;
      }
    }
    const Eigen::Matrix4d world_from_part =
        holder != nullptr ? WorldFromNode(holder) : Eigen::Matrix4d::Identity();
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const Eigen::Vector4d bind(part->mVertices[v].x, part->mVertices[v].y, part->mVertices[v].z,
                                 1.0);
      CheckPosition(path, "vertex positions", m, v, bind.head<3>());
      std::vector<std::pair<int, double>> skin;
      Eigen::Vector4d rest = Eigen::Vector4d::Zero();
      double total = 0.0;
      for (const auto& [b, w] : influences[v]) {
        rest += w * (skinning[b] * bind);
        total += w;
        const int bone = bone_of_node[name_index.at(part->mBones[b]->mName.C_Str())];
        bool merged = false;
        for (auto& entry : skin) {
          if (entry.first == bone) {
            entry.second += w;
            merged = true;
          }
        }
        if (!merged) skin.push_back({bone, w});
      }
      if (total > 0) {
        rest /= total;
        // Each bone's bind matrix should put the vertex at the same rest position; where the
        // file's rest pose is not its bind pose they disagree and the template is a blend.
        for (const auto& [b, w] : influences[v]) {
          const double spread = ((skinning[b] * bind).head<3>() - rest.head<3>()).norm();
          local_report.max_bind_mismatch_units =
              std::max(local_report.max_bind_mismatch_units, spread);
        }
      } else {
        rest = world_from_part * bind;
        skin = {{bone_for_node(fallback_node), 1.0}};
      }
      // The bind and node matrices may still send a sane vertex out of range.
      CheckPosition(path, "rest-pose vertex positions", m, v, rest.head<3>());
      raw_positions.push_back(rest.head<3>());
      raw_influences.push_back(std::move(skin));
      if (any_texcoords) {
        if (part->HasTextureCoords(0)) {
          raw_texcoords.emplace_back(part->mTextureCoords[0][v].x, part->mTextureCoords[0][v].y);
        } else {
          raw_texcoords.emplace_back(0.0, 0.0);
        }
      }
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= part->mNumVertices)
          throw Error(path + ": expected face indices below " + std::to_string(part->mNumVertices) +
                      " in mesh " + std::to_string(m) + ", found " +
                      std::to_string(face.mIndices[k]));
      }
      raw_faces.emplace_back(base + face.mIndices[0], base + face.mIndices[1],
                             base + face.mIndices[2]);
    }
  }
  local_report.part_begin.push_back(static_cast<int>(raw_positions.size()));

  // Units.
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : raw_positions) box.extend(p);
  local_report.height_in_units = raw_positions.empty() ? 0.0 : box.sizes().maxCoeff();
  const double mm =
      options.mm_per_unit > 0 ? options.mm_per_unit : GuessMmPerUnit(local_report.height_in_units);
  local_report.mm_per_unit = mm;
  for (Eigen::Vector3d& p : raw_positions) p *= mm;
  Mesh scaled;
  scaled.vertices = raw_positions;
  CheckMeshCoordinates(path + " (in mm)", scaled);

  // Skeleton.
  Character character;
  character.source_path = path;
  Skeleton& skeleton = character.skeleton;
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  AddJoint(&skeleton, "root_tx", JointType::kPrismatic, -1, Eigen::Vector3d::UnitX(), zero,
           identity, 1000.0, "root_tx");
  AddJoint(&skeleton, "root_ty", JointType::kPrismatic, 0, Eigen::Vector3d::UnitY(), zero, identity,
           1000.0, "root_ty");
  AddJoint(&skeleton, "root_tz", JointType::kPrismatic, 1, Eigen::Vector3d::UnitZ(), zero, identity,
           1000.0, "root_tz");
  std::vector<RigidTransformd> rest(nodes.size());
  std::vector<int> last_joint(nodes.size());
  for (size_t n = 0; n < nodes.size(); ++n) {
    double scale_error = 0.0;
    rest[n] = RigidPart(world_from_node[n], mm, &scale_error);
    local_report.max_node_scale_error = std::max(local_report.max_node_scale_error, scale_error);
    const int p = nodes[n].parent;
    const RigidTransformd parent_from_node = p < 0 ? rest[n] : rest[p].Inverse() * rest[n];
    const int parent_joint = p < 0 ? 2 : last_joint[p];
    const std::string& name = nodes[n].name;
    AddJoint(&skeleton, name + "_rz", JointType::kRevolute, parent_joint, Eigen::Vector3d::UnitZ(),
             parent_from_node.translation, parent_from_node.rotation, 1.0, name + "_rz");
    AddJoint(&skeleton, name + "_ry", JointType::kRevolute, skeleton.NumJoints() - 1,
             Eigen::Vector3d::UnitY(), zero, identity, 1.0, name + "_ry");
    AddJoint(&skeleton, name, JointType::kRevolute, skeleton.NumJoints() - 1,
             Eigen::Vector3d::UnitX(), zero, identity, 1.0, name + "_rx");
    last_joint[n] = skeleton.NumJoints() - 1;
  }
  skeleton.Finalize();

  // Weld and build the template.
  std::vector<int> representatives;
  const std::vector<int> welded = Weld(raw_positions, options.weld_distance_mm, &representatives);
  Mesh& mesh = character.mesh;
  for (int r : representatives) mesh.vertices.push_back(raw_positions[r]);
  for (const Eigen::Vector3i& f : raw_faces) {
    const Eigen::Vector3i w(welded[f[0]], welded[f[1]], welded[f[2]]);
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
      ++local_report.dropped_faces;
      continue;
    }
    mesh.faces.push_back(w);
    if (any_texcoords) mesh.face_texcoords.push_back(f);
  }
  if (any_texcoords) {
    mesh.texcoords = std::move(raw_texcoords);
    mesh.texture_path = FindDiffuseTexture(scene, path);
  }
  mesh.Validate(path);

  Skin& skin = character.skin;
  skin.bone_names = bone_names;
  for (const std::string& name : bone_names) skin.bone_joint.push_back(skeleton.FindJoint(name));
  for (int r : representatives) skin.AddVertex(raw_influences[r]);
  skin.NormalizeWeights();

  character.rest_dofs = Eigen::VectorXd::Zero(skeleton.NumDofs());
  character.Validate();

  local_report.vertex_of_raw = welded;
  local_report.raw_of_vertex = representatives;
  if (report != nullptr) *report = std::move(local_report);
  return character;
}

}  // namespace deepcap
