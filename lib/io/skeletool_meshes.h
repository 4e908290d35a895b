// Skeletool mesh sequences (`Skeletool Meshes file v2.1`): per line `frameId x0 y0 z0 x1 ...`.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace deepcap {

struct MeshSequence {
  std::vector<int> frame_ids;
  std::vector<std::vector<Eigen::Vector3d>> frames;  // vertex positions, mm
};

// `expected_vertices` < 0 takes the count from the first frame and requires it on every line.
MeshSequence ReadSkeletoolMeshes(const std::string& path, int expected_vertices = -1);
MeshSequence ParseSkeletoolMeshes(const std::string& name, std::string contents,
                                  int expected_vertices = -1);
void WriteSkeletoolMeshes(const std::string& path, const MeshSequence& sequence);

}  // namespace deepcap
