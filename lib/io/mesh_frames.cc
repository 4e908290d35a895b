#include "io/mesh_frames.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "io/mesh_io.h"

namespace deepcap {

MeshFrameFormat ParseMeshFrameFormat(const std::string& value, const std::string& flag) {
  if (value == "obj") return MeshFrameFormat::kObj;
  if (value == "ply") return MeshFrameFormat::kPly;
  throw Error(flag + ": expected obj or ply, found '" + value + "'");
}

std::string MeshFramePath(const std::string& dir, int frame, MeshFrameFormat format) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.%s", frame,
                format == MeshFrameFormat::kObj ? "obj" : "ply");
  return (std::filesystem::path(dir) / name).string();
}

void WriteMeshFrame(const std::string& dir, int frame, MeshFrameFormat format, const Mesh& mesh,
                    const std::vector<Eigen::Vector3d>& vertices) {
  const std::string path = MeshFramePath(dir, frame, format);
  if (static_cast<int>(vertices.size()) != mesh.NumVertices())
    throw Error(path + ": expected " + std::to_string(mesh.NumVertices()) +
                " vertices (the template's), found " + std::to_string(vertices.size()));
  std::filesystem::create_directories(dir);
  // Only the positions change; faces, texcoords and the texture are the template's.
  Mesh posed;
  posed.vertices = vertices;
  posed.faces = mesh.faces;
  posed.texcoords = mesh.texcoords;
  posed.face_texcoords = mesh.face_texcoords;
  posed.texture_path = mesh.texture_path;
  if (format == MeshFrameFormat::kObj) {
    WriteObj(path, posed);
  } else {
    WritePly(path, posed);
  }
}

}  // namespace deepcap
