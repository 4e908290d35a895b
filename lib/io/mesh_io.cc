// Mesh reading by extension and the assimp path for formats without a native reader.
#include "io/mesh_io.h"

#include <assimp/postprocess.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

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

void AppendNodeMeshes(const aiScene* scene, const aiNode* node,
                      const Eigen::Matrix4d& world_from_parent, bool with_texcoords, Mesh* mesh) {
  const Eigen::Matrix4d world_from_node = world_from_parent * ToEigen(node->mTransformation);
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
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
      const Eigen::Vector3i tri(base + face.mIndices[0], base + face.mIndices[1],
                                base + face.mIndices[2]);
      mesh->faces.push_back(tri);
      if (with_texcoords) mesh->face_texcoords.push_back(tri);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    AppendNodeMeshes(scene, node->mChildren[c], world_from_node, with_texcoords, mesh);
}

}  // namespace

Mesh ReadMeshWithAssimp(const std::string& path, const MeshReadOptions& options) {
  Assimp::Importer importer;
  const aiScene* scene =
      ImportScene(&importer, path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  bool with_texcoords = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    with_texcoords |= scene->mMeshes[m]->HasTextureCoords(0);
  Mesh mesh;
  AppendNodeMeshes(scene, scene->mRootNode, Eigen::Matrix4d::Identity(), with_texcoords, &mesh);
  if (mesh.faces.empty()) throw Error(path + ": expected a triangle mesh, found no triangles");
  if (with_texcoords) mesh.texture_path = FindDiffuseTexture(scene, path);
  ScaleVertices(options.scale, &mesh);
  mesh.Validate(path);
  return mesh;
}

Mesh ReadMesh(const std::string& path, const MeshReadOptions& options) {
  const std::string ext = LowerExtension(path);
  if (ext == ".obj" || ext == ".ply") {
    Mesh mesh = ext == ".obj" ? ReadObj(path) : ReadPly(path);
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
