// One mesh file per frame in a folder (`deepcap pose --mesh_out`, `deepcap export
// --format=obj|ply`): DIR/<frame:06d>.obj or .ply, each the template's faces (and, for OBJ, its
// texture coordinates and texture) with that frame's world vertices (mm).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/mesh.h"

namespace deepcap {

enum class MeshFrameFormat { kObj, kPly };

// "obj" or "ply"; throws Error "FLAG: expected obj or ply, found 'VALUE'".
MeshFrameFormat ParseMeshFrameFormat(const std::string& value, const std::string& flag);

// DIR/<frame:06d>.obj or .ply.
std::string MeshFramePath(const std::string& dir, int frame, MeshFrameFormat format);

// Writes `mesh` (its faces, texcoords and texture) with `vertices` (one per template vertex)
// to MeshFramePath, atomically, creating `dir` when needed. Throws Error naming the file for a
// vertex count that does not match the template.
void WriteMeshFrame(const std::string& dir, int frame, MeshFrameFormat format, const Mesh& mesh,
                    const std::vector<Eigen::Vector3d>& vertices);

}  // namespace deepcap
