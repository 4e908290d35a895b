#include "io/opencv_cameras.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <random>

#include "core/error.h"
#include "io/one_camera_intri.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

Rig TwoCameras() {
  Rig rig;
  for (int i = 0; i < 2; ++i) {
    Camera camera;
    camera.name = i == 0 ? "01" : "cam_b";
    camera.fx = 1234.5 + i;
    camera.fy = 1230.25;
    camera.cx = 959.5;
    camera.cy = 539.75 - i;
    camera.skew = 0.1 * i;
    camera.k1 = -0.21 + 0.01 * i;
    camera.k2 = 0.034;
    camera.p1 = 0.037 * (i == 0);  // real EasyMocap calibrations carry tangential terms and k3
    camera.p2 = -0.012;
    camera.k3 = 0.5;
    camera.k4 = 0.25 * i;  // rational terms: 8 values written for camera 1 only
    camera.width = i == 0 ? 1920 : 0;
    camera.height = i == 0 ? 1080 : 0;
    camera.cam_from_world.rotation =
        Eigen::AngleAxisd(0.3 + i, Eigen::Vector3d(1, 2, -3).normalized()).matrix();
    camera.cam_from_world.translation = Eigen::Vector3d(125.0, -250.5, 3000.0 + i);
    rig.cameras.push_back(camera);
  }
  return rig;
}

void ExpectSameIntrinsics(const Camera& a, const Camera& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.K(), b.K());
  EXPECT_EQ(a.DistortionCoefficients(), b.DistortionCoefficients());
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.cam_from_world.rotation, b.cam_from_world.rotation);
}

std::string Write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

constexpr const char* kIntri = testing::kOneCameraIntri;

constexpr char kExtri[] = R"(%YAML:1.0
---
names:
  - "01"
R_01: !!opencv-matrix
  rows: 3
  cols: 1
  dt: d
  data: [0.0, 0.0, 1.5707963267948966]
T_01: !!opencv-matrix
  rows: 3
  cols: 1
  dt: d
  data: [0.1, -0.2, 3.0]
)";

TEST(OpenCvCamerasTest, RoundTripIsExactInMillimetres) {
  const std::string dir = testing::TempDir("opencv_cameras_rt");
  const Rig rig = TwoCameras();
  WriteOpenCvCameras(dir + "/intri.yml", dir + "/extri.yml", rig, 1.0);
  const Rig read = ReadOpenCvCameras(dir + "/intri.yml", dir + "/extri.yml", 1.0);
  ASSERT_EQ(read.Size(), 2);
  for (int i = 0; i < 2; ++i) {
    ExpectSameIntrinsics(read.cameras[i], rig.cameras[i]);
    EXPECT_EQ(read.cameras[i].cam_from_world.translation,
              rig.cameras[i].cam_from_world.translation);
  }
  // Only the two outputs, no temporary files.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    files += entry.is_regular_file();
  EXPECT_EQ(files, 2);
}

TEST(OpenCvCamerasTest, RoundTripInMetres) {
  // EasyMocap stores T in metres: the mm -> m -> mm round trip is exact up to rounding.
  const std::string dir = testing::TempDir("opencv_cameras_m");
  const Rig rig = TwoCameras();
  WriteOpenCvCameras(dir + "/intri.yml", dir + "/extri.yml", rig);
  const Rig read = ReadOpenCvCameras(dir + "/intri.yml", dir + "/extri.yml");
  ASSERT_EQ(read.Size(), 2);
  for (int i = 0; i < 2; ++i) {
    ExpectSameIntrinsics(read.cameras[i], rig.cameras[i]);
    EXPECT_LT(
        (read.cameras[i].cam_from_world.translation - rig.cameras[i].cam_from_world.translation)
            .norm(),
        1e-9);
  }
  // The Rodrigues vector written next to Rot agrees with it.
  cv::FileStorage fs(dir + "/extri.yml", cv::FileStorage::READ);
  cv::Mat rvec;
  fs["R_cam_b"] >> rvec;
  const Eigen::Vector3d w(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
  EXPECT_NEAR(w.norm(), 1.3, 1e-12);
  EXPECT_LT((w.normalized() - Eigen::Vector3d(1, 2, -3).normalized()).norm(), 1e-12);
}

TEST(OpenCvCamerasTest, ReadsEasyMocapFiles) {
  const std::string dir = testing::TempDir("opencv_cameras_easymocap");
  const Rig rig =
      ReadOpenCvCameras(Write(dir + "/intri.yml", kIntri), Write(dir + "/extri.yml", kExtri));
  ASSERT_EQ(rig.Size(), 1);
  const Camera& camera = rig.cameras[0];
  EXPECT_EQ(camera.name, "01");
  EXPECT_EQ(camera.fx, 1000.0);
  EXPECT_EQ(camera.fy, 1001.0);
  EXPECT_EQ(camera.cx, 640.0);
  EXPECT_EQ(camera.cy, 360.0);
  EXPECT_EQ(camera.k1, -0.1);
  EXPECT_EQ(camera.k2, 0.02);
  EXPECT_EQ(camera.p1, 0.001);
  EXPECT_EQ(camera.p2, 0.0);
  EXPECT_EQ(camera.width, 1280);
  EXPECT_EQ(camera.height, 720);
  // R_01 = 90 degrees about z; T in metres -> mm.
  EXPECT_LT(
      (camera.cam_from_world.rotation - Eigen::Matrix3d({{0, -1, 0}, {1, 0, 0}, {0, 0, 1}})).norm(),
      1e-12);
  EXPECT_LT((camera.cam_from_world.translation - Eigen::Vector3d(100, -200, 3000)).norm(), 1e-9);
  // Rot_<cam>, when present, is preferred over R_<cam>.
  std::string extri = kExtri;
  extri +=
      "Rot_01: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
      "  data: [1., 0., 0., 0., 1., 0., 0., 0., 1.]\n";
  const Rig with_rot = ReadOpenCvCameras(dir + "/intri.yml", Write(dir + "/extri2.yml", extri));
  EXPECT_EQ(with_rot.cameras[0].cam_from_world.rotation, Eigen::Matrix3d::Identity());
}

TEST(OpenCvCamerasTest, MissingKeysNameFileAndKey) {
  const std::string dir = testing::TempDir("opencv_cameras_bad");
  const std::string intri = Write(dir + "/intri.yml", kIntri);
  const std::string extri = Write(dir + "/extri.yml", kExtri);
  const auto error_of = [&](const std::string& intri_path, const std::string& extri_path) {
    try {
      ReadOpenCvCameras(intri_path, extri_path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string text = kExtri;
  text.replace(text.find("T_01"), 4, "X_01");
  const std::string no_t = Write(dir + "/no_t.yml", text);
  EXPECT_THAT(error_of(intri, no_t), HasSubstr(no_t + ": expected key 'T_01'"));
  text = kExtri;
  text.replace(text.find("R_01"), 4, "Q_01");
  const std::string no_r = Write(dir + "/no_r.yml", text);
  EXPECT_THAT(error_of(intri, no_r), HasSubstr(no_r + ": expected key 'R_01' or 'Rot_01'"));
  text = kIntri;
  text.replace(text.find("K_01"), 4, "J_01");
  const std::string no_k = Write(dir + "/no_k.yml", text);
  EXPECT_THAT(error_of(no_k, extri), HasSubstr(no_k + ": expected key 'K_01'"));
  text = kIntri;
  text.replace(text.find("rows: 3"), 7, "rows: 2");
  text.replace(text.find(", 0., 0., 1.]"), 13, "]");
  const std::string small_k = Write(dir + "/small_k.yml", text);
  EXPECT_THAT(error_of(small_k, extri),
              HasSubstr(small_k + ": expected key 'K_01' with 9 values, found '6 values'"));
  text = kIntri;
  text.replace(text.find("names"), 5, "cams");
  const std::string no_names = Write(dir + "/no_names.yml", text);
  text = kExtri;
  text.replace(text.find("names"), 5, "cams");
  const std::string no_names_e = Write(dir + "/no_names_e.yml", text);
  EXPECT_THAT(error_of(no_names, no_names_e), HasSubstr(no_names + ": expected key 'names'"));
  EXPECT_EQ(error_of(no_names, extri), "no error");  // names from extri.yml
  // Mutation check: a name listed twice gave two identical cameras.
  text = kIntri;
  text.replace(text.find("  - \"01\"\n"), 9, "  - \"01\"\n  - cam_b\n  - \"01\"\n");
  const std::string twice = Write(dir + "/twice.yml", text);
  EXPECT_THAT(error_of(twice, extri),
              HasSubstr(twice + ":6: expected each camera name once under 'names' (this one is on "
                                "line 4 already), found '01'"));
  const std::string garbage = Write(dir + "/garbage.yml", "%YAML:1.0\n---\nK_01: [1, 2\n");
  EXPECT_THAT(error_of(garbage, extri), HasSubstr(garbage));
  EXPECT_THAT(error_of(dir + "/absent.yml", extri), HasSubstr(dir + "/absent.yml"));
}

// A public EasyMocap calibration lists 32 cameras in intri.yml and 11 in extri.yml.
TEST(OpenCvCamerasTest, KeepsTheCamerasBothFilesName) {
  const std::string dir = testing::TempDir("opencv_cameras_both");
  Rig rig = TwoCameras();
  WriteOpenCvCameras(dir + "/intri.yml", dir + "/extri.yml", rig);
  Rig one = rig;
  one.cameras.erase(one.cameras.begin());
  WriteOpenCvCameras(dir + "/intri1.yml", dir + "/extri1.yml", one);
  ::testing::internal::CaptureStderr();
  const Rig read = ReadOpenCvCameras(dir + "/intri.yml", dir + "/extri1.yml");
  const std::string warning = ::testing::internal::GetCapturedStderr();
  ASSERT_EQ(read.Size(), 1);
  EXPECT_EQ(read.cameras[0].name, "cam_b");
  EXPECT_THAT(warning, HasSubstr("dropping cameras without extrinsics"));
  EXPECT_THAT(warning, HasSubstr(": 01\n"));
  // And the other way round.
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(ReadOpenCvCameras(dir + "/intri1.yml", dir + "/extri.yml").Size(), 1);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr("dropping cameras"));
}

TEST(OpenCvCamerasTest, DistortionCountsAndThinPrismTermsAreChecked) {
  const std::string dir = testing::TempDir("opencv_cameras_dist");
  const std::string extri = Write(dir + "/extri.yml", kExtri);
  const auto with_dist = [&](const std::string& name, int cols, const std::string& data) {
    std::string text = kIntri;
    text.replace(text.find("cols: 5"), 7, "cols: " + std::to_string(cols));
    text.replace(text.find("[-0.1, 0.02, 0.001, 0.0, 0.0]"), 29, data);
    return Write(dir + "/" + name, text);
  };
  const Rig eight = ReadOpenCvCameras(
      with_dist("eight.yml", 8, "[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]"), extri);
  EXPECT_EQ(eight.cameras[0].DistortionCoefficients(),
            (std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8}));
  const Rig four = ReadOpenCvCameras(with_dist("four.yml", 4, "[0.1, 0.2, 0.3, 0.4]"), extri);
  EXPECT_EQ(four.cameras[0].k3, 0.0);
  EXPECT_EQ(four.cameras[0].p2, 0.4);
  const Rig zero_prism = ReadOpenCvCameras(
      with_dist("zp.yml", 12, "[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0, 0, 0, 0]"), extri);
  EXPECT_EQ(zero_prism.cameras[0].k6, 0.8);
  const std::string prism =
      with_dist("prism.yml", 12, "[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.01, 0, 0, 0]");
  EXPECT_THROW(
      {
        try {
          ReadOpenCvCameras(prism, extri);
        } catch (const Error& e) {
          EXPECT_THAT(e.what(), HasSubstr(prism + ": expected 'dist_01' without thin-prism"));
          throw;
        }
      },
      Error);
  const std::string six = with_dist("six.yml", 6, "[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]");
  EXPECT_THROW(ReadOpenCvCameras(six, extri), Error);
}

TEST(OpenCvCamerasTest, FailedWriteLeavesNothing) {
  const std::string dir = testing::TempDir("opencv_cameras_fail");
  Rig rig = TwoCameras();
  rig.cameras[1].name = "bad/name";  // not a valid FileStorage key
  EXPECT_THROW(WriteOpenCvCameras(dir + "/intri.yml", dir + "/extri.yml", rig), Error);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace deepcap
