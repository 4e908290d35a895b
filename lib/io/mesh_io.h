// Mesh files. OBJ, PLY and OFF are read natively so vertex order and texture coordinates are kept
// exactly (the Skeletool template is an OBJ) and corrupt files are refused; other formats (glTF,
// FBX, Collada, X, ...) go through assimp, with all meshes of the scene merged in world
// coordinates.
#pragma once

#include <string>

#include "model/mesh.h"

namespace deepcap {

struct MeshReadOptions {
  double scale = 1.0;  // multiply positions (e.g. 1000 for files in metres)
};

// Vertex coordinates beyond this (in file units: 10 km for the usual millimetres) are no part of
// a capture, only of a corrupt file; the mesh readers refuse them like non-finite ones (the same
// bound as kMaxPointMillimetres), so later stages never square 1e308 into inf.
constexpr double kMaxMeshCoordinate = 1e7;

// Throws Error "<source>: expected vertex coordinates finite and within +-1e7, found vertex N at
// (x, y, z)" for the first vertex that is not.
void CheckMeshCoordinates(const std::string& source, const Mesh& mesh);

// By extension, case-insensitive: .obj, .ply and .off natively, anything else through assimp.
Mesh ReadMesh(const std::string& path, const MeshReadOptions& options = {});

// OBJ: v (extra values such as colours ignored), vt, f with v, v/vt, v/vt/vn or v//vn corners,
// negative (relative) indices; polygons are fan-triangulated; vn, o, g, s, l, p are ignored. The
// texture is map_Kd of the first usemtl material in the mtllib file(s) next to the OBJ, as an
// absolute path (a missing .mtl just means no texture). In a file that mixes faces with and
// without vt, the faces without get one extra (0, 0) texcoord. Errors name file and line.
Mesh ReadObj(const std::string& path);
// PLY: ascii, binary_little_endian or binary_big_endian; vertex x y z (+ s t, u v or texture_u
// texture_v as per-vertex texcoords), face list vertex_indices (any integer types, polygons
// fan-triangulated) and optionally MeshLab's per-corner 'texcoord' list; other properties and
// elements are skipped. "comment TextureFile" names the texture. Errors name file and line (ascii
// header and body) or byte offset (binary body).
Mesh ReadPly(const std::string& path);
// OFF (ASCII): an optional [ST][C][N]OFF keyword, then 'vertices faces [edges]', one vertex per
// line (x y z, then nx ny nz with N, r g b [a] with C, s t with ST as per-vertex texcoords; only
// positions and texcoords are kept), one face per line ('k i1 ... ik', 0-based indices, k >= 3,
// optionally followed by an r g b [a] colour; polygons fan-triangulated), '#' comments. Strict:
// counts must fit in the file and match its lines (nothing may follow the last face), indices
// must be in range, values finite and coordinates within +-1e7. 4OFF, nOFF and binary OFF are
// refused. Errors name file and line.
Mesh ReadOff(const std::string& path);
// All meshes of the scene placed by their nodes' world transforms (no skinning), triangulated,
// with texcoords of channel 0 and the first material's diffuse texture.
Mesh ReadMeshWithAssimp(const std::string& path, const MeshReadOptions& options = {});

// Writes by extension (.obj or .ply), atomically. OBJ keeps texcoords and writes <stem>.mtl with
// the texture when the mesh has one; numbers are written in their shortest exact form, so a
// round trip is exact. PLY is binary little-endian with double x y z, plus double s t when every
// vertex has a single texcoord (otherwise texcoords are left out).
void WriteMesh(const std::string& path, const Mesh& mesh);
void WriteObj(const std::string& path, const Mesh& mesh);
void WritePly(const std::string& path, const Mesh& mesh);

}  // namespace deepcap
