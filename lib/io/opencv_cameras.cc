#include "io/opencv_cameras.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <opencv2/core.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/rotation.h"
#include "core/text_file.h"

namespace deepcap {
namespace {

cv::FileStorage OpenForReading(const std::string& path) {
  // Camera files are ASCII text. Other bytes are refused before OpenCV 4.6's YAML parser sees
  // them: fuzzing found 200-byte inputs with control and high bytes on which it never returns.
  const std::string text = ReadFileToString(path);
  int line = 1;
  for (const char c : text) {
    const unsigned char byte = static_cast<unsigned char>(c);
    if (byte == '\n') ++line;
    if ((byte < 0x20 && byte != '\n' && byte != '\r' && byte != '\t') || byte >= 0x7f) {
      char found[16];
      std::snprintf(found, sizeof(found), "byte 0x%02X", byte);
      ThrowFileError(path, line, "an ASCII text file (OpenCV FileStorage YAML)", found);
    }
  }
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    ThrowFileError(path, 0, "an OpenCV FileStorage YAML file", e.err);
  } catch (const std::exception& e) {
    // OpenCV 4.6's parser lets std::length_error out of some malformed files (found by fuzzing).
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
  // Checked before OpenCV reads it: its reader allocates rows x cols as written (fuzzing found a
  // 48 GB allocation from a 30-byte header).
  if (!node.isMap()) {
    ThrowFileError(path, 0, "key '" + key + "' as an opencv-matrix (rows, cols, dt, data)");
  }
  const cv::FileNode rows = node["rows"], cols = node["cols"], data = node["data"];
  const auto small_int = [&](const cv::FileNode& n) {
    return n.isInt() && static_cast<int>(n) >= 1 && static_cast<int>(n) <= max_count;
  };
  if (!small_int(rows) || !small_int(cols) || !data.isSeq() ||
      static_cast<int>(rows) * static_cast<int>(cols) != static_cast<int>(data.size())) {
    ThrowFileError(path, 0,
                   "key '" + key +
                       "' as an opencv-matrix (rows, cols, dt, data of rows x cols "
                       "values, at most " +
                       std::to_string(max_count) + ")");
  }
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

Rig ReadCameras(const std::string& intri_path, const std::string& extri_path, double mm_per_unit);

}  // namespace

Rig ReadOpenCvCameras(const std::string& intri_path, const std::string& extri_path,
                      double mm_per_unit) {
  // OpenCV's FileNode asserts by throwing cv::Exception (a key looked up in a list, a wrong node
  // type); any that the checks below do not anticipate still becomes a one-line Error.
  try {
    return ReadCameras(intri_path, extri_path, mm_per_unit);
  } catch (const cv::Exception& e) {
    ThrowFileError(intri_path + " or " + extri_path, 0, "OpenCV FileStorage camera files", e.err);
  }
}

namespace {

Rig ReadCameras(const std::string& intri_path, const std::string& extri_path, double mm_per_unit) {
  cv::FileStorage intri = OpenForReading(intri_path);
  cv::FileStorage extri = OpenForReading(extri_path);
  const std::vector<std::string> intri_names = ReadNames(intri);
  const std::vector<std::string> extri_names = ReadNames(extri);
  if (intri_names.empty() && extri_names.empty()) {
    ThrowFileError(intri_path, 0, "key 'names' with a sequence of camera names");
  }
  // Real calibrations list more cameras in one file than the other (a public EasyMocap one has
  // 32 intrinsics and 11 extrinsics): keep the cameras both name, in intri's order, and say
  // which were dropped.
  std::vector<std::string> names;
  std::string dropped;
  const std::vector<std::string>& primary = intri_names.empty() ? extri_names : intri_names;
  const std::vector<std::string>& other = intri_names.empty() ? intri_names : extri_names;
  const std::string* names_file = intri_names.empty() ? &extri_path : &intri_path;
  for (const std::string& name : primary) {
    if (name.empty()) ThrowFileError(*names_file, 0, "camera names (strings) under 'names'");
    if (other.empty() || std::find(other.begin(), other.end(), name) != other.end()) {
      names.push_back(name);
    } else {
      dropped += (dropped.empty() ? "" : " ") + name;
    }
  }
  if (!dropped.empty()) {
    std::cerr << (intri_names.empty() ? extri_path : intri_path) << ": warning: dropping cameras "
              << "without " << (intri_names.empty() ? "intrinsics" : "extrinsics") << " in "
              << (intri_names.empty() ? intri_path : extri_path) << ": " << dropped << "\n";
  }
  std::string unmatched;  // in the other file only
  for (const std::string& name : other) {
    if (std::find(primary.begin(), primary.end(), name) == primary.end())
      unmatched += (unmatched.empty() ? "" : " ") + name;
  }
  if (!unmatched.empty()) {
    std::cerr << extri_path << ": warning: dropping cameras without intrinsics in " << intri_path
              << ": " << unmatched << "\n";
  }
  if (names.empty()) {
    ThrowFileError(extri_path, 0, "at least one camera named in both " + intri_path + " and it");
  }
  Rig rig;
  for (const std::string& name : names) {
    if (name.empty()) ThrowFileError(*names_file, 0, "camera names (strings) under 'names'");
    Camera camera;
    camera.name = name;
    const cv::Mat k = ReadMatrix(intri, intri_path, "K_" + name, 9, 9);
    Eigen::Matrix3d k_eigen;
    for (int i = 0; i < 9; ++i) k_eigen(i / 3, i % 3) = k.at<double>(i);
    camera.SetK(k_eigen);
    // dist = k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]], OpenCV's order. The thin-prism
    // and tilt terms are outside the camera model: refused when non-zero.
    if (!intri["dist_" + name].empty()) {
      const cv::Mat dist = ReadMatrix(intri, intri_path, "dist_" + name, 4, 14);
      const int count = dist.cols;
      if (count != 4 && count != 5 && count != 8 && count != 12 && count != 14) {
        ThrowFileError(intri_path, 0, "'dist_" + name + "' with 4, 5, 8, 12 or 14 values",
                       std::to_string(count) + " values");
      }
      std::vector<double> c(8, 0.0);
      for (int i = 0; i < dist.cols; ++i) {
        const double v = dist.at<double>(i);
        if (!std::isfinite(v)) {
          ThrowFileError(intri_path, 0, "finite distortion coefficients in 'dist_" + name + "'");
        }
        if (i < 8) {
          c[i] = v;
        } else if (v != 0.0) {
          ThrowFileError(intri_path, 0,
                         "'dist_" + name + "' without thin-prism or tilt terms (values 9-14)");
        }
      }
      camera.SetDistortionCoefficients(c);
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

}  // namespace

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
      // 5 values (EasyMocap's usual) unless the rational terms are set.
      std::vector<double> c = camera.DistortionCoefficients();
      if (camera.k4 == 0 && camera.k5 == 0 && camera.k6 == 0) c.resize(5);
      cv::Mat dist(c, true);
      dist = dist.reshape(1, 1);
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
