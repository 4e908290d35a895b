#include "io/opencv_cameras.h"

#include <cstdio>
#include <iostream>
#include <opencv2/core.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/rotation.h"

namespace deepcap {
namespace {

cv::FileStorage OpenForReading(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    ThrowFileError(path, 0, "an OpenCV FileStorage YAML file", e.what());
  }
  if (!fs.isOpened()) throw Error(path + ": cannot open file for reading");
  return fs;
}

std::vector<std::string> ReadNames(const cv::FileStorage& fs) {
  std::vector<std::string> names;
  const cv::FileNode node = fs["names"];
  if (!node.isSeq()) return names;
  for (const cv::FileNode& item : node) {
    // EasyMocap writes names as strings; numbers ("1") are accepted too.
    if (item.isString()) {
      names.push_back(static_cast<std::string>(item));
    } else if (item.isInt()) {
      names.push_back(std::to_string(static_cast<int>(item)));
    } else {
      names.push_back("");
    }
  }
  return names;
}

// A matrix under `key` with `count` elements (any shape), as doubles.
cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::string& path, const std::string& key,
                   int min_count, int max_count) {
  const cv::FileNode node = fs[key];
  if (node.empty()) ThrowFileError(path, 0, "key '" + key + "'");
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    ThrowFileError(path, 0, "key '" + key + "' as an opencv-matrix", e.what());
  }
  const int count = static_cast<int>(m.total()) * m.channels();
  if (m.empty() || count < min_count || count > max_count) {
    ThrowFileError(path, 0,
                   "key '" + key + "' with " + std::to_string(min_count) +
                       (max_count > min_count ? " to " + std::to_string(max_count) : "") +
                       " values",
                   std::to_string(count) + " values");
  }
  cv::Mat d;
  m.reshape(1, 1).convertTo(d, CV_64F);
  return d;  // one row
}

void WriteMatrix(cv::FileStorage& fs, const std::string& key, const cv::Mat& m) { fs << key << m; }

}  // namespace

Rig ReadOpenCvCameras(const std::string& intri_path, const std::string& extri_path,
                      double mm_per_unit) {
  cv::FileStorage intri = OpenForReading(intri_path);
  cv::FileStorage extri = OpenForReading(extri_path);
  std::vector<std::string> names = ReadNames(intri);
  const std::string* names_file = &intri_path;
  if (names.empty()) {
    names = ReadNames(extri);
    names_file = &extri_path;
  }
  if (names.empty()) ThrowFileError(intri_path, 0, "key 'names' with a sequence of camera names");
  Rig rig;
  for (const std::string& name : names) {
    if (name.empty()) ThrowFileError(*names_file, 0, "camera names (strings) under 'names'");
    Camera camera;
    camera.name = name;
    const cv::Mat k = ReadMatrix(intri, intri_path, "K_" + name, 9, 9);
    Eigen::Matrix3d k_eigen;
    for (int i = 0; i < 9; ++i) k_eigen(i / 3, i % 3) = k.at<double>(i);
    camera.SetK(k_eigen);
    // dist = k1 k2 p1 p2 [k3 ...]: the camera model keeps k1, k2; the rest is dropped with a
    // warning (EasyMocap calibrations usually have them near zero).
    if (!intri["dist_" + name].empty()) {
      const cv::Mat dist = ReadMatrix(intri, intri_path, "dist_" + name, 2, 14);
      camera.k1 = dist.at<double>(0);
      camera.k2 = dist.at<double>(1);
      for (int i = 2; i < dist.cols; ++i) {
        if (dist.at<double>(i) != 0.0) {
          std::cerr << intri_path << ": warning: camera '" << name
                    << "': ignoring distortion beyond k1, k2 (p1 p2 k3 ...)\n";
          break;
        }
      }
    }
    const cv::FileNode h = intri["H_" + name], w = intri["W_" + name];
    if (h.isInt() || h.isReal()) camera.height = static_cast<int>(static_cast<double>(h));
    if (w.isInt() || w.isReal()) camera.width = static_cast<int>(static_cast<double>(w));

    Eigen::Matrix3d rotation;
    if (!extri["Rot_" + name].empty()) {
      const cv::Mat r = ReadMatrix(extri, extri_path, "Rot_" + name, 9, 9);
      for (int i = 0; i < 9; ++i) rotation(i / 3, i % 3) = r.at<double>(i);
    } else {
      if (extri["R_" + name].empty())
        ThrowFileError(extri_path, 0, "key 'R_" + name + "' or 'Rot_" + name + "'");
      // Rodrigues vector = axis-angle (same convention as cv::Rodrigues).
      const cv::Mat rvec = ReadMatrix(extri, extri_path, "R_" + name, 3, 3);
      rotation = AxisAngleToRotationMatrix<double>(
          Eigen::Vector3d(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2)));
    }
    const cv::Mat t = ReadMatrix(extri, extri_path, "T_" + name, 3, 3);
    camera.cam_from_world.rotation = rotation;
    camera.cam_from_world.translation =
        Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2)) * mm_per_unit;
    rig.cameras.push_back(camera);
  }
  return rig;
}

void WriteOpenCvCameras(const std::string& intri_path, const std::string& extri_path,
                        const Rig& rig, double mm_per_unit) {
  // TemporaryPathFor keeps the .yml extension, which FileStorage uses to pick YAML.
  const std::string intri_tmp = TemporaryPathFor(intri_path);
  const std::string extri_tmp = TemporaryPathFor(extri_path);
  std::vector<std::string> names;
  for (const Camera& camera : rig.cameras) names.push_back(camera.name);
  const std::string* current = &intri_path;
  try {
    cv::FileStorage intri(intri_tmp, cv::FileStorage::WRITE);
    if (!intri.isOpened()) throw Error(intri_path + ": cannot open file for writing");
    intri << "names" << names;
    for (const Camera& camera : rig.cameras) {
      cv::Mat k(3, 3, CV_64F);
      const Eigen::Matrix3d k_eigen = camera.K();
      for (int i = 0; i < 9; ++i) k.at<double>(i) = k_eigen(i / 3, i % 3);
      WriteMatrix(intri, "K_" + camera.name, k);
      cv::Mat dist = (cv::Mat_<double>(1, 5) << camera.k1, camera.k2, 0.0, 0.0, 0.0);
      WriteMatrix(intri, "dist_" + camera.name, dist);
      if (camera.width > 0 && camera.height > 0) {
        intri << "H_" + camera.name << camera.height;
        intri << "W_" + camera.name << camera.width;
      }
    }
    intri.release();

    current = &extri_path;
    cv::FileStorage extri(extri_tmp, cv::FileStorage::WRITE);
    if (!extri.isOpened()) throw Error(extri_path + ": cannot open file for writing");
    extri << "names" << names;
    for (const Camera& camera : rig.cameras) {
      cv::Mat rot(3, 3, CV_64F);
      for (int i = 0; i < 9; ++i) rot.at<double>(i) = camera.cam_from_world.rotation(i / 3, i % 3);
      const Eigen::Vector3d w = RotationMatrixToAxisAngle(camera.cam_from_world.rotation);
      cv::Mat rvec = (cv::Mat_<double>(3, 1) << w[0], w[1], w[2]);
      const Eigen::Vector3d t = camera.cam_from_world.translation / mm_per_unit;
      cv::Mat tvec = (cv::Mat_<double>(3, 1) << t[0], t[1], t[2]);
      WriteMatrix(extri, "R_" + camera.name, rvec);
      WriteMatrix(extri, "Rot_" + camera.name, rot);
      WriteMatrix(extri, "T_" + camera.name, tvec);
    }
    extri.release();
  } catch (const cv::Exception& e) {
    std::remove(intri_tmp.c_str());
    std::remove(extri_tmp.c_str());
    throw Error(*current + ": cannot write camera file: " + e.what());
  } catch (...) {
    std::remove(intri_tmp.c_str());
    std::remove(extri_tmp.c_str());
    throw;
  }
  try {
    RenameFile(intri_tmp, intri_path);
  } catch (...) {
    std::remove(extri_tmp.c_str());
    throw;
  }
  RenameFile(extri_tmp, extri_path);
}

}  // namespace deepcap
