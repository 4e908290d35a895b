// Mesh files. OBJ and PLY are read natively so vertex order and texture coordinates are kept
// exactly (the Skeletool template is an OBJ); other formats (glTF, FBX, Collada, X, ...) go
// through assimp, with all meshes of the scene merged in world coordinates.
#pragma once

#include <string>

#include "model/mesh.h"

namespace deepcap {

struct MeshReadOptions {
  double scale = 1.0;  // multiply positions (e.g. 1000 for files in metres)
};

Mesh ReadMesh(const std::string& path, const MeshReadOptions& options = {});
Mesh ReadObj(const std::string& path);
Mesh ReadPly(const std::string& path);
Mesh ReadMeshWithAssimp(const std::string& path, const MeshReadOptions& options = {});

// Writes by extension (.obj or .ply), atomically. OBJ keeps texcoords and writes an .mtl with
// the texture when the mesh has one.
void WriteMesh(const std::string& path, const Mesh& mesh);
void WriteObj(const std::string& path, const Mesh& mesh);
void WritePly(const std::string& path, const Mesh& mesh);

}  // namespace deepcap
