#include "model/mesh.h"

#include "core/error.h"

namespace deepcap {

Eigen::AlignedBox3d Mesh::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : vertices) box.extend(v);
  return box;
}

std::vector<Eigen::Vector3d> Mesh::VertexNormals() const {
  std::vector<Eigen::Vector3d> normals(vertices.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& f : faces) {
    const Eigen::Vector3d n =
        (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
    for (int k = 0; k < 3; ++k) normals[f[k]] += n;
  }
  for (Eigen::Vector3d& n : normals) {
    const double norm = n.norm();
    if (norm > 0) n /= norm;
  }
  return normals;
}

void Mesh::Validate(const std::string& source) const {
  const int n = NumVertices();
  for (size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (faces[i][k] < 0 || faces[i][k] >= n)
        throw Error(source + ": face " + std::to_string(i) + " refers to vertex " +
                    std::to_string(faces[i][k]) + " of " + std::to_string(n));
    }
  }
  const int nt = static_cast<int>(texcoords.size());
  for (size_t i = 0; i < face_texcoords.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (face_texcoords[i][k] < 0 || face_texcoords[i][k] >= nt)
        throw Error(source + ": face " + std::to_string(i) + " refers to texcoord " +
                    std::to_string(face_texcoords[i][k]) + " of " + std::to_string(nt));
    }
  }
}

}  // namespace deepcap
