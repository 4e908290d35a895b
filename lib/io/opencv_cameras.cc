#include "io/opencv_cameras.h"

#include <Eigen/LU>  // determinant
#include <cmath>
#include <iostream>
#include <map>
#include <opencv2/core.hpp>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/rotation.h"
#include "io/opencv_yaml.h"
#include "io/skeletool_text.h"  // FormatDouble

namespace deepcap {
namespace {

// Distortion coefficients beyond this magnitude are no lens (as io/skeletool_calibration.cc).
constexpr double kMaxDistortion = 1e6;

std::vector<std::string> ReadNames(const OpenCvYamlFile& file) {
  std::vector<std::string> names;
  const OpenCvYamlValue* value = file.Find("names");
  if (value == nullptr) return names;
  if (value->kind != OpenCvYamlValue::Kind::kList) {
    file.Fail(value->line, "'names' as a list of camera names", DescribeKind(value->kind));
  }
  std::map<std::string, int> first_line;
  for (const OpenCvYamlScalar& item : value->list) {
    // EasyMocap writes names as strings ("01" quoted); unquoted words and numbers are names too.
    if (item.text.empty()) file.Fail(item.line, "camera names (non-empty strings) under 'names'");
    // A name listed twice would make two cameras of one K_, dist_, R_ and T_.
    const auto [at, fresh] = first_line.emplace(item.text, item.line);
    if (!fresh)
      file.Fail(item.line,
                "each camera name once under 'names' (this one is on line " +
                    std::to_string(at->second) + " already)",
                item.text);
    names.push_back(item.text);
  }
  return names;
}

// The opencv-matrix under `key` with `min_count` to `max_count` values (any shape); its values
// are finite (the YAML reader refuses others).
const OpenCvYamlMatrix& ReadMatrix(const OpenCvYamlFile& file, const std::string& key,
                                   int min_count, int max_count) {
  const OpenCvYamlValue* value = file.Find(key);
  if (value == nullptr) ThrowFileError(file.name, 0, "key '" + key + "'");
  if (value->kind != OpenCvYamlValue::Kind::kMatrix) {
    file.Fail(value->line, "key '" + key + "' as an opencv-matrix (rows, cols, dt, data)",
              DescribeKind(value->kind));
  }
  const int count = static_cast<int>(value->matrix.data.size());
  if (count < min_count || count > max_count) {
    ThrowFileError(file.name, 0,
                   "key '" + key + "' with " + std::to_string(min_count) +
                       (max_count > min_count ? " to " + std::to_string(max_count) : "") +
                       " values",
                   std::to_string(count) + " values");
  }
  return value->matrix;
}

// H_<cam> / W_<cam>: a non-negative integer (some writers print "1080.0"); absent: 0 (unknown).
int ReadImageSize(const OpenCvYamlFile& file, const std::string& key, const char* what) {
  const OpenCvYamlValue* value = file.Find(key);
  if (value == nullptr) return 0;
  const std::string expected =
      "'" + key + "' as the image " + what + " in pixels (a non-negative integer)";
  if (value->kind != OpenCvYamlValue::Kind::kScalar) {
    file.Fail(value->line, expected, DescribeKind(value->kind));
  }
  const double size = file.Number(value->scalar, expected);
  if (size < 0 || size > 1e9 || std::floor(size) != size) {
    file.Fail(value->line, expected, value->scalar.text);
  }
  return static_cast<int>(size);
}

void WriteMatrix(cv::FileStorage& fs, const std::string& key, const cv::Mat& m) { fs << key << m; }

}  // namespace

Rig ReadOpenCvCameras(const std::string& intri_path, const std::string& extri_path,
                      double mm_per_unit) {
  // Read with our own YAML-subset reader, not cv::FileStorage: OpenCV 4.6's parser hangs and
  // over-allocates on some malformed inputs (fuzzing).
  const OpenCvYamlFile intri = ReadOpenCvYaml(intri_path);
  const OpenCvYamlFile extri = ReadOpenCvYaml(extri_path);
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
  // Sets, not searches of the lists: a file may name many cameras (fuzzing).
  const std::set<std::string> primary_set(primary.begin(), primary.end());
  const std::set<std::string> other_set(other.begin(), other.end());
  for (const std::string& name : primary) {
    if (other.empty() || other_set.count(name) != 0) {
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
    if (primary_set.count(name) == 0) unmatched += (unmatched.empty() ? "" : " ") + name;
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
    Camera camera;
    camera.name = name;
    const OpenCvYamlMatrix& k = ReadMatrix(intri, "K_" + name, 9, 9);
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> k_eigen(k.data.data());
    // Camera::SetK keeps fx, skew, cx, fy, cy: any other shape would be misread.
    if (k_eigen.row(2) != Eigen::RowVector3d(0, 0, 1) || k_eigen(1, 0) != 0) {
      intri.Fail(k.data_line, "'K_" + name + "' of the form [fx s cx, 0 fy cy, 0 0 1]");
    }
    if (!(k_eigen(0, 0) > 0 && k_eigen(1, 1) > 0)) {
      intri.Fail(k.data_line, "positive focal lengths fx, fy (pixels) in 'K_" + name + "'",
                 "fx " + FormatDouble(k_eigen(0, 0)) + ", fy " + FormatDouble(k_eigen(1, 1)));
    }
    camera.SetK(k_eigen);
    // dist = k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]], OpenCV's order. The thin-prism
    // and tilt terms are outside the camera model: refused when non-zero.
    if (intri.Find("dist_" + name) != nullptr) {
      const OpenCvYamlMatrix& dist = ReadMatrix(intri, "dist_" + name, 4, 14);
      const int count = static_cast<int>(dist.data.size());
      if (count != 4 && count != 5 && count != 8 && count != 12 && count != 14) {
        intri.Fail(dist.data_line, "'dist_" + name + "' with 4, 5, 8, 12 or 14 values",
                   std::to_string(count) + " values");
      }
      std::vector<double> c(8, 0.0);
      for (int i = 0; i < count; ++i) {
        const double v = dist.data[i];
        // As the Skeletool reader: larger coefficients are no lens and overflow the projection.
        if (!(std::abs(v) <= kMaxDistortion)) {
          intri.Fail(dist.data_line, "'dist_" + name + "' within +-1e6", FormatDouble(v));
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
    camera.height = ReadImageSize(intri, "H_" + name, "height");
    camera.width = ReadImageSize(intri, "W_" + name, "width");

    Eigen::Matrix3d rotation;
    if (extri.Find("Rot_" + name) != nullptr) {
      const OpenCvYamlMatrix& r = ReadMatrix(extri, "Rot_" + name, 9, 9);
      for (int i = 0; i < 9; ++i) rotation(i / 3, i % 3) = r.data[i];
      // Files print 16 digits or fewer (hand-made ones): orthonormal to a loose tolerance.
      if (!((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() < 1e-4 &&
            rotation.determinant() > 0)) {
        extri.Fail(r.data_line, "'Rot_" + name + "' a rotation (orthonormal, determinant +1)");
      }
    } else {
      if (extri.Find("R_" + name) == nullptr)
        ThrowFileError(extri_path, 0, "key 'R_" + name + "' or 'Rot_" + name + "'");
      // Rodrigues vector = axis-angle (same convention as cv::Rodrigues).
      const OpenCvYamlMatrix& r = ReadMatrix(extri, "R_" + name, 3, 3);
      const Eigen::Vector3d rvec(r.data[0], r.data[1], r.data[2]);
      // Its length overflows beyond 1e154 and the rotation would be NaN.
      if (!std::isfinite(rvec.norm())) {
        extri.Fail(r.data_line, "'R_" + name + "' a Rodrigues vector of finite length (radians)");
      }
      rotation = AxisAngleToRotationMatrix<double>(rvec);
    }
    const OpenCvYamlMatrix& t = ReadMatrix(extri, "T_" + name, 3, 3);
    camera.cam_from_world.rotation = rotation;
    camera.cam_from_world.translation =
        Eigen::Vector3d(t.data[0], t.data[1], t.data[2]) * mm_per_unit;
    if (!camera.cam_from_world.translation.allFinite()) {
      extri.Fail(t.data_line,
                 "'T_" + name + "' finite in millimetres (x " + FormatDouble(mm_per_unit) + ")");
    }
    rig.cameras.push_back(camera);
  }
  return rig;
}

void WriteOpenCvCameras(const std::string& intri_path, const std::string& extri_path,
                        const Rig& rig, double mm_per_unit) {
  // Written to memory (".yml" picks YAML), then by WriteStringAtomically: FileStorage does not
  // report failing writes, so a full disk would leave a cut file behind.
  std::vector<std::string> names;
  for (const Camera& camera : rig.cameras) names.push_back(camera.name);
  const std::string* current = &intri_path;
  std::string intri_text, extri_text;
  try {
    cv::FileStorage intri(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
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
    intri_text = intri.releaseAndGetString();

    current = &extri_path;
    cv::FileStorage extri(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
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
    extri_text = extri.releaseAndGetString();
  } catch (const cv::Exception& e) {
    throw Error(*current + ": cannot write camera file: " + e.what());
  }
  WriteStringAtomically(intri_path, intri_text);
  WriteStringAtomically(extri_path, extri_text);
}

}  // namespace deepcap
