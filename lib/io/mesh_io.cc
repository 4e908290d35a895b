// Mesh reading by extension and the assimp path for formats without a native reader.
#include "io/mesh_io.h"

#include <assimp/postprocess.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "io/assimp_scene.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

std::string LowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void ScaleVertices(double scale, Mesh* mesh) {
  if (scale == 1.0) return;
  for (Eigen::Vector3d& v : mesh->vertices) v *= scale;
}

void AppendNodeMeshes(const std::string& path, const aiScene* scene, const aiNode* node,
                      const Eigen::Matrix4d& world_from_parent, bool with_texcoords, Mesh* mesh) {
  const Eigen::Matrix4d world_from_node = world_from_parent * ToEigen(node->mTransformation);
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    if (node->mMeshes[i] >= scene->mNumMeshes)
      throw Error(path + ": expected node meshes below " + std::to_string(scene->mNumMeshes) +
                  ", found " + std::to_string(node->mMeshes[i]));
    const aiMesh* part = scene->mMeshes[node->mMeshes[i]];
    const int base = mesh->NumVertices();
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      mesh->vertices.push_back((world_from_node * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>());
      if (with_texcoords) {
        if (part->HasTextureCoords(0)) {
          const aiVector3D& t = part->mTextureCoords[0][v];
          mesh->texcoords.emplace_back(t.x, t.y);
        } else {
          mesh->texcoords.emplace_back(0.0, 0.0);
        }
      }
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      // Checked per part: an index past this part would land silently in the next one.
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= part->mNumVertices)
          throw Error(path + ": expected face indices below " + std::to_string(part->mNumVertices) +
                      ", found " + std::to_string(face.mIndices[k]));
      }
      const Eigen::Vector3i tri(base + face.mIndices[0], base + face.mIndices[1],
                                base + face.mIndices[2]);
      mesh->faces.push_back(tri);
      if (with_texcoords) mesh->face_texcoords.push_back(tri);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    AppendNodeMeshes(path, scene, node->mChildren[c], world_from_node, with_texcoords, mesh);
}

}  // namespace

void CheckMeshCoordinates(const std::string& source, const Mesh& mesh) {
  for (int i = 0; i < mesh.NumVertices(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    // allFinite first: Eigen's maxCoeff may skip a nan.
    if (v.allFinite() && v.cwiseAbs().maxCoeff() <= kMaxMeshCoordinate) continue;
    std::ostringstream found;
    found << "vertex " << i << " at (" << v.x() << ", " << v.y() << ", " << v.z() << ")";
    throw Error(source + ": expected vertex coordinates finite and within +-1e7, found " +
                found.str());
  }
}

Mesh ReadMeshWithAssimp(const std::string& path, const MeshReadOptions& options) {
  Assimp::Importer importer;
  // Validation runs before the other steps: a truncated OFF or one with a raised face count
  // otherwise reaches TriangulateProcess, whose ai_assert aborts the process.
  const aiScene* scene = ImportScene(
      &importer, path,
      aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  bool with_texcoords = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    with_texcoords |= scene->mMeshes[m]->HasTextureCoords(0);
  Mesh mesh;
  AppendNodeMeshes(path, scene, scene->mRootNode, Eigen::Matrix4d::Identity(), with_texcoords,
                   &mesh);
  if (mesh.faces.empty()) throw Error(path + ": expected a triangle mesh, found no triangles");
  CheckMeshCoordinates(path, mesh);  // after the node transforms, in file units
  if (with_texcoords) mesh.texture_path = FindDiffuseTexture(scene, path);
  ScaleVertices(options.scale, &mesh);
  mesh.Validate(path);
  return mesh;
}

Mesh ReadMesh(const std::string& path, const MeshReadOptions& options) {
  const std::string ext = LowerExtension(path);
  if (ext == ".obj" || ext == ".ply" || ext == ".off") {
    Mesh mesh = ext == ".obj" ? ReadObj(path) : ext == ".ply" ? ReadPly(path) : ReadOff(path);
    ScaleVertices(options.scale, &mesh);
    return mesh;
  }
  return ReadMeshWithAssimp(path, options);
}

void WriteMesh(const std::string& path, const Mesh& mesh) {
  const std::string ext = LowerExtension(path);
  if (ext == ".obj") return WriteObj(path, mesh);
  if (ext == ".ply") return WritePly(path, mesh);
  throw Error(path + ": expected a mesh file name ending in .obj or .ply, found '" + ext + "'");
}

}  // namespace deepcap
