// Shared helpers for the assimp-based readers: importing with file-naming errors and converting
// assimp's float matrices to Eigen doubles.
#pragma once

#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <Eigen/Core>
#include <string>

#include "core/rigid_transform.h"

namespace deepcap {

// Imports `path` with `flags`; throws Error naming the file when it is missing, assimp cannot
// read it, or (with `require_meshes`) it holds no mesh. A text .X file is checked first
// (io/x_text_check.h). The scene is owned by `importer`.
const aiScene* ImportScene(Assimp::Importer* importer, const std::string& path, unsigned flags,
                           bool require_meshes = true);

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m);

// Product of the node's and all its ancestors' mTransformation (parent_from_node chain).
Eigen::Matrix4d WorldFromNode(const aiNode* node);

// The rigid part of an affine world matrix (polar decomposition of its 3x3 block), with the
// translation multiplied by `mm_per_unit`. `scale_error` (optional) gets max |singular value - 1|.
RigidTransformd RigidPart(const Eigen::Matrix4d& world, double mm_per_unit,
                          double* scale_error = nullptr);

// Absolute path of the first material's diffuse texture that names a file (relative names are
// resolved next to `path`; embedded "*N" textures are skipped); empty when there is none.
std::string FindDiffuseTexture(const aiScene* scene, const std::string& path);

}  // namespace deepcap
