// Triangle mesh with optional texture coordinates. Positions in mm.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace deepcap {

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;           // vertex indices, counter-clockwise
  std::vector<Eigen::Vector2d> texcoords;       // (u, v) as stored in the file
  std::vector<Eigen::Vector3i> face_texcoords;  // per face, indices into texcoords; empty if none
  std::string texture_path;                     // resolved path of the diffuse texture, or empty

  int NumVertices() const { return static_cast<int>(vertices.size()); }
  int NumFaces() const { return static_cast<int>(faces.size()); }
  bool HasTexcoords() const { return !face_texcoords.empty(); }

  Eigen::AlignedBox3d Bounds() const;
  // Area-weighted vertex normals (unit; zero for isolated vertices).
  std::vector<Eigen::Vector3d> VertexNormals() const;
  // Throws Error unless every face index is in range.
  void Validate(const std::string& source) const;
};

}  // namespace deepcap
