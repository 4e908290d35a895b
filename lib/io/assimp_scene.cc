#include "io/assimp_scene.h"

#include <assimp/DefaultLogger.hpp>
#include <assimp/LogStream.hpp>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "io/x_text_check.h"

namespace deepcap {
namespace {

// Keeps the first message assimp logs as an error. Importers such as OFF log an error and go on
// (an out-of-range face index becomes the last vertex, a bad corner count drops the face), so a
// corrupt file would otherwise load as a different mesh.
class FirstError : public Assimp::LogStream {
 public:
  void write(const char* message) override {
    if (first.empty()) first = message;
  }
  std::string first;
};

// Installs FirstError on assimp's (process-wide) logger for one import.
class ScopedErrorLog {
 public:
  ScopedErrorLog() {
    had_logger_ = !Assimp::DefaultLogger::isNullLogger();
    if (!had_logger_) Assimp::DefaultLogger::create(nullptr, Assimp::Logger::NORMAL, 0);
    Assimp::DefaultLogger::get()->attachStream(&stream_, Assimp::Logger::Err);
  }
  ~ScopedErrorLog() {
    Assimp::DefaultLogger::get()->detachStream(&stream_, Assimp::Logger::Err);
    if (!had_logger_) Assimp::DefaultLogger::kill();
  }
  std::string First() const {
    std::string message = stream_.first;
    while (!message.empty() && (message.back() == '\n' || message.back() == '\r'))
      message.pop_back();
    return message;
  }

 private:
  FirstError stream_;
  bool had_logger_ = false;  // someone else's logger: left in place
};

}  // namespace

const aiScene* ImportScene(Assimp::Importer* importer, const std::string& path, unsigned flags,
                           bool require_meshes) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw Error(path + ": cannot open file for reading");
  // assimp's X parser wraps negative and overflowing counts and indices without a word.
  CheckXFileBeforeImport(path);
  ScopedErrorLog log;
  const aiScene* scene = importer->ReadFile(path, flags);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw Error(path + ": expected a scene assimp can read, found an error: " +
                PrintableExcerpt(importer->GetErrorString(), 200));  // assimp quotes whole lines
  if (!log.First().empty())
    throw Error(path + ": expected a scene assimp reads without errors, found: " +
                PrintableExcerpt(log.First(), 200));
  if (require_meshes && scene->mNumMeshes == 0)
    throw Error(path + ": expected a mesh, found a scene without meshes");
  // An importer marks a scene it could only read in part (animation-only files are incomplete
  // by design, hence only where meshes are required).
  if (require_meshes && (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw Error(path + ": expected a complete scene, found one assimp read only in part");
  return scene;
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out(r, c) = m[r][c];
  }
  return out;
}

Eigen::Matrix4d WorldFromNode(const aiNode* node) {
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
  for (const aiNode* n = node; n != nullptr; n = n->mParent)
    world = ToEigen(n->mTransformation) * world;
  return world;
}

RigidTransformd RigidPart(const Eigen::Matrix4d& world, double mm_per_unit, double* scale_error) {
  const Eigen::Matrix3d a = world.block<3, 3>(0, 0);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  const Eigen::Matrix3d v = svd.matrixV();
  // A mirroring matrix has no rotation; flip the weakest axis (reported through scale_error).
  if ((u * v.transpose()).determinant() < 0) u.col(2) = -u.col(2);
  if (scale_error != nullptr) {
    const Eigen::Vector3d s = svd.singularValues();
    *scale_error = (s.array() - 1.0).abs().maxCoeff();
    if (a.determinant() < 0) *scale_error = std::max(*scale_error, 2.0);
  }
  return RigidTransformd(u * v.transpose(), world.block<3, 1>(0, 3) * mm_per_unit);
}

std::string FindDiffuseTexture(const aiScene* scene, const std::string& path) {
  for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
    aiString name;
    if (scene->mMaterials[m]->GetTexture(aiTextureType_DIFFUSE, 0, &name) != AI_SUCCESS) continue;
    std::string file = name.C_Str();
    if (file.empty() || file[0] == '*') continue;
    std::replace(file.begin(), file.end(), '\\', '/');
    const std::filesystem::path base = std::filesystem::path(path).parent_path();
    return std::filesystem::absolute(base / file).lexically_normal().string();
  }
  return "";
}

}  // namespace deepcap
