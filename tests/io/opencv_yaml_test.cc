#include "io/opencv_yaml.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <random>

#include "core/error.h"
#include "core/text_file.h"
#include "io/one_camera_intri.h"
#include "io/opencv_cameras.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& text) {
  try {
    ParseOpenCvYaml("f.yml", text);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

std::string WithHeader(const std::string& body) { return "%YAML:1.0\n---\n" + body; }

// As EasyMocap's calibration writes them (OpenCV 4 through Python), with comments, an unquoted
// name, a flow list and CRLF lines added.
constexpr char kEasyMocapIntri[] =
    "%YAML:1.0\r\n"
    "---\r\n"
    "# cameras of the studio\r\n"
    "names:\r\n"
    "   - \"01\"  # quoted\r\n"
    "   - cam_b\r\n"
    "K_01: !!opencv-matrix\r\n"
    "   rows: 3\r\n"
    "   cols: 3\r\n"
    "   dt: d\r\n"
    "   data: [ 1.1437032470703125e+03, 0., 5.1179986572265625e+02, 0.,\r\n"
    "\r\n"
    "       1.1437032470703125e+03, 5.1299999999999989e+02, 0., 0., 1. ]\r\n"
    "dist_01: !!opencv-matrix\r\n"
    "   rows: 1\r\n"
    "   cols: 5\r\n"
    "   dt: d\r\n"
    "   data: [ -1.5e-01, 2.0e-02, 0., 0., 0. ]\r\n"
    "H_01: 1080\r\n"
    "W_01: 1920.0\r\n"
    "order: [ '01', cam_b,\r\n"
    "  \"x y\" ]\r\n";

TEST(OpenCvYaml, ReadsEasyMocapFiles) {
  const OpenCvYamlFile file = ParseOpenCvYaml("intri.yml", kEasyMocapIntri);
  EXPECT_EQ(file.values.size(), 6u);
  const OpenCvYamlValue* names = file.Find("names");
  ASSERT_NE(names, nullptr);
  ASSERT_EQ(names->kind, OpenCvYamlValue::Kind::kList);
  ASSERT_EQ(names->list.size(), 2u);
  EXPECT_EQ(names->list[0].text, "01");
  EXPECT_TRUE(names->list[0].quoted);
  EXPECT_EQ(names->list[0].line, 5);
  EXPECT_EQ(names->list[1].text, "cam_b");
  EXPECT_FALSE(names->list[1].quoted);
  const OpenCvYamlValue* k = file.Find("K_01");
  ASSERT_NE(k, nullptr);
  ASSERT_EQ(k->kind, OpenCvYamlValue::Kind::kMatrix);
  EXPECT_EQ(k->line, 7);
  EXPECT_EQ(k->matrix.rows, 3);
  EXPECT_EQ(k->matrix.cols, 3);
  EXPECT_EQ(k->matrix.channels, 1);
  EXPECT_EQ(k->matrix.depth, 'd');
  EXPECT_EQ(k->matrix.data_line, 11);
  EXPECT_EQ(k->matrix.data,
            (std::vector<double>{1.1437032470703125e+03, 0, 5.1179986572265625e+02, 0,
                                 1.1437032470703125e+03, 5.1299999999999989e+02, 0, 0, 1}));
  EXPECT_EQ(file.Find("dist_01")->matrix.data, (std::vector<double>{-0.15, 0.02, 0, 0, 0}));
  const OpenCvYamlValue* h = file.Find("H_01");
  ASSERT_EQ(h->kind, OpenCvYamlValue::Kind::kScalar);
  EXPECT_EQ(file.Number(h->scalar, "H_01"), 1080.0);
  EXPECT_EQ(file.Number(file.Find("W_01")->scalar, "W_01"), 1920.0);
  const OpenCvYamlValue* order = file.Find("order");
  ASSERT_EQ(order->kind, OpenCvYamlValue::Kind::kList);
  ASSERT_EQ(order->list.size(), 3u);
  EXPECT_EQ(order->list[0].text, "01");
  EXPECT_EQ(order->list[1].text, "cam_b");
  EXPECT_EQ(order->list[2].text, "x y");
  EXPECT_EQ(order->list[2].line, 22);
  EXPECT_EQ(file.Find("absent"), nullptr);
  // "%YAML 1.x", no "---", comments after the tag and numbers, fields in another order.
  const OpenCvYamlFile other =
      ParseOpenCvYaml("f.yml",
                      "%YAML 1.2\nnames:\n - a\n - 'b'\nM: !!opencv-matrix # c\n  dt: i\n"
                      "  data: [1, 2] # d\n  cols: 2 # c\n  rows: 1\n");
  EXPECT_EQ(other.Find("names")->list.size(), 2u);
  EXPECT_EQ(other.Find("M")->matrix.data, (std::vector<double>{1, 2}));
}

// What cv::FileStorage writes reads back value for value: strings needing quotes and escapes,
// lists, scalars, and matrices of each type.
TEST(OpenCvYaml, ReadsWhatOpenCvWrites) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  const std::vector<std::string> names = {"01",  "cam b", "a,b", "q\"x",       "it's", "",
                                          "-x",  "x\ty",  "nan", "#c",         "a: b", "1.5",
                                          "(a)", "a/b;c", "+1",  "back\\slash"};
  fs << "names" << names;
  const std::vector<double> doubles = {1, 0.1, -0.0, 1e300, -1e-300, 1450, 5e-324};
  fs << "doubles" << doubles;
  fs << "ints" << std::vector<int>{1, -2, 3};
  fs << "empty" << std::vector<int>();
  fs << "i" << 1080 << "d" << 2.5 << "s"
     << "hello";
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1e3, 1e3);
  cv::Mat m(7, 5, CV_64F);
  for (int i = 0; i < 35; ++i) m.at<double>(i) = uniform(random) * std::pow(10.0, i % 9 - 4);
  fs << "M" << m;
  cv::Mat f(2, 3, CV_32F);
  for (int i = 0; i < 6; ++i) f.at<float>(i) = static_cast<float>(uniform(random));
  fs << "F" << f;
  fs << "U3" << cv::Mat(2, 3, CV_8UC3, cv::Scalar(1, 2, 255));
  fs << "E" << cv::Mat();
  fs << "S" << cv::Mat(1, 2, CV_16S, cv::Scalar(-32768));
  fs << "I" << cv::Mat(1, 2, CV_32S, cv::Scalar(-2147483647));
  fs << "H" << cv::Mat(1, 2, CV_16F, cv::Scalar(1.5));
  const std::string text = fs.releaseAndGetString();
  SCOPED_TRACE(text);

  const OpenCvYamlFile file = ParseOpenCvYaml("w.yml", text);
  const OpenCvYamlValue* read_names = file.Find("names");
  ASSERT_NE(read_names, nullptr);
  ASSERT_EQ(read_names->list.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) EXPECT_EQ(read_names->list[i].text, names[i]);
  std::vector<double> read_doubles;
  for (const OpenCvYamlScalar& s : file.Find("doubles")->list)
    read_doubles.push_back(file.Number(s, "doubles"));
  EXPECT_EQ(read_doubles, doubles);
  EXPECT_EQ(file.Find("ints")->list.size(), 3u);
  EXPECT_EQ(file.Number(file.Find("ints")->list[1], "ints"), -2.0);
  EXPECT_EQ(file.Find("empty")->kind, OpenCvYamlValue::Kind::kList);
  EXPECT_TRUE(file.Find("empty")->list.empty());
  EXPECT_EQ(file.Number(file.Find("i")->scalar, "i"), 1080.0);
  EXPECT_EQ(file.Number(file.Find("d")->scalar, "d"), 2.5);
  EXPECT_EQ(file.Find("s")->scalar.text, "hello");

  const OpenCvYamlMatrix& rm = file.Find("M")->matrix;
  EXPECT_EQ(rm.rows, 7);
  EXPECT_EQ(rm.cols, 5);
  ASSERT_EQ(rm.data.size(), 35u);
  for (int i = 0; i < 35; ++i) EXPECT_EQ(rm.data[i], m.at<double>(i)) << i;  // bit for bit
  const OpenCvYamlMatrix& rf = file.Find("F")->matrix;
  EXPECT_EQ(rf.depth, 'f');
  ASSERT_EQ(rf.data.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(static_cast<float>(rf.data[i]), f.at<float>(i)) << i;
  const OpenCvYamlMatrix& u3 = file.Find("U3")->matrix;
  EXPECT_EQ(u3.channels, 3);
  EXPECT_EQ(u3.depth, 'u');
  ASSERT_EQ(u3.data.size(), 18u);
  EXPECT_EQ(u3.data[2], 255.0);
  EXPECT_EQ(file.Find("E")->matrix.rows, 0);
  EXPECT_TRUE(file.Find("E")->matrix.data.empty());
  EXPECT_EQ(file.Find("S")->matrix.data, (std::vector<double>{-32768, -32768}));
  EXPECT_EQ(file.Find("I")->matrix.data, (std::vector<double>{-2147483647, -2147483647}));
  EXPECT_EQ(file.Find("H")->matrix.data, (std::vector<double>{1.5, 1.5}));
}

// WriteOpenCvCameras' files read back through both readers with the same values.
TEST(OpenCvYaml, CameraFilesReadBackByOpenCvAndByUs) {
  Rig rig;
  for (int i = 0; i < 3; ++i) {
    Camera camera;
    camera.name = i == 0 ? "01" : "cam_" + std::to_string(i);
    camera.fx = 1234.5 + i;
    camera.fy = 1230.25;
    camera.cx = 959.5;
    camera.cy = 539.75 - i;
    camera.k1 = -0.21 + 0.01 * i;
    camera.p1 = 0.037;
    camera.k4 = 0.25 * (i == 2);
    camera.width = 1920;
    camera.height = 1080;
    camera.cam_from_world.rotation =
        Eigen::AngleAxisd(0.3 + i, Eigen::Vector3d(1, 2, -3).normalized()).matrix();
    camera.cam_from_world.translation = Eigen::Vector3d(125.0, -250.5, 3000.0 + i);
    rig.cameras.push_back(camera);
  }
  const std::string dir = testing::TempDir("opencv_yaml_cameras");
  WriteOpenCvCameras(dir + "/intri.yml", dir + "/extri.yml", rig);
  int matrices = 0;
  for (const std::string& path : {dir + "/intri.yml", dir + "/extri.yml"}) {
    SCOPED_TRACE(path);
    const OpenCvYamlFile ours = ReadOpenCvYaml(path);
    cv::FileStorage theirs(path, cv::FileStorage::READ);
    ASSERT_TRUE(theirs.isOpened());
    std::vector<std::string> names;
    theirs["names"] >> names;
    ASSERT_EQ(ours.Find("names")->list.size(), names.size());
    for (size_t i = 0; i < names.size(); ++i) {
      EXPECT_EQ(ours.Find("names")->list[i].text, names[i]);
    }
    EXPECT_EQ(ours.values.size(), theirs.root().keys().size());
    for (const std::string& key : theirs.root().keys()) {
      SCOPED_TRACE(key);
      const OpenCvYamlValue* value = ours.Find(key);
      ASSERT_NE(value, nullptr);
      const cv::FileNode node = theirs[key];
      if (node.isMap()) {
        ASSERT_EQ(value->kind, OpenCvYamlValue::Kind::kMatrix);
        cv::Mat m;
        node >> m;
        ASSERT_EQ(value->matrix.rows, m.rows);
        ASSERT_EQ(value->matrix.cols, m.cols);
        for (int i = 0; i < static_cast<int>(m.total()); ++i)
          EXPECT_EQ(value->matrix.data[i], m.at<double>(i));
        ++matrices;
      } else if (node.isInt()) {
        EXPECT_EQ(ours.Number(value->scalar, key), static_cast<int>(node));
      }
    }
  }
  EXPECT_EQ(matrices, 3 * 5);
  // And as cameras.
  const Rig read = ReadOpenCvCameras(dir + "/intri.yml", dir + "/extri.yml");
  ASSERT_EQ(read.Size(), 3);
  EXPECT_EQ(read.cameras[2].K(), rig.cameras[2].K());
  EXPECT_EQ(read.cameras[2].DistortionCoefficients(), rig.cameras[2].DistortionCoefficients());
}

constexpr char kMatrix[] =
    "%YAML:1.0\n"
    "---\n"
    "K: !!opencv-matrix\n"
    "   rows: 3\n"
    "   cols: 3\n"
    "   dt: d\n"
    "   data: [ 1., 0., 2., 0., 1.,\n"
    "       3., 0., 0., 1. ]\n"
    "H: 940\n";

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

constexpr const char* kIntri = testing::kOneCameraIntri;

constexpr char kExtri[] = R"(%YAML:1.0
---
names:
  - "01"
Rot_01: !!opencv-matrix
  rows: 3
  cols: 3
  dt: d
  data: [0., -1., 0., 1., 0., 0., 0., 0., 1.]
T_01: !!opencv-matrix
  rows: 3
  cols: 1
  dt: d
  data: [0.1, -0.2, 3.0]
)";

// The camera reader on top: values the camera model cannot hold are errors naming the line.
TEST(OpenCvYaml, CameraValuesAreCheckedWithTheLine) {
  const std::string dir = testing::TempDir("opencv_yaml_camera_values");
  const auto error_of = [&](const std::string& intri, const std::string& extri) {
    std::ofstream(dir + "/intri.yml") << intri;
    std::ofstream(dir + "/extri.yml") << extri;
    try {
      ReadOpenCvCameras(dir + "/intri.yml", dir + "/extri.yml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string intri = dir + "/intri.yml", extri = dir + "/extri.yml";
  EXPECT_EQ(error_of(kIntri, kExtri), "no error");
  const auto intri_with = [&](const std::string& from, const std::string& to) {
    return error_of(Replaced(kIntri, from, to), kExtri);
  };
  const auto extri_with = [&](const std::string& from, const std::string& to) {
    return error_of(kIntri, Replaced(kExtri, from, to));
  };
  EXPECT_THAT(intri_with("[1000., 0.", "[-1000., 0."),
              HasSubstr(intri + ":9: expected positive focal lengths fx, fy (pixels) in 'K_01', "
                                "found 'fx -1000, fy 1001'"));
  EXPECT_THAT(intri_with("0., 0., 1.]", "0., 0., 2.]"),
              HasSubstr(intri + ":9: expected 'K_01' of the form [fx s cx, 0 fy cy, 0 0 1]"));
  EXPECT_THAT(intri_with("0.02,", "2e7,"),
              HasSubstr(intri + ":14: expected 'dist_01' within +-1e6, found '2e+07'"));
  EXPECT_THAT(error_of(Replaced(Replaced(kIntri, "cols: 5", "cols: 3"), "0.001, 0.0, 0.0]", "0.0]"),
                       kExtri),
              HasSubstr(intri + ": expected key 'dist_01' with 4 to 14 values, found '3 values'"));
  EXPECT_THAT(
      error_of(Replaced(Replaced(kIntri, "cols: 5", "cols: 6"), "0.0, 0.0]", "0.0, 0.0, 0.0]"),
               kExtri),
      HasSubstr(intri + ":14: expected 'dist_01' with 4, 5, 8, 12 or 14 values"));
  EXPECT_THAT(intri_with("H_01: 720", "H_01: 720.5"),
              HasSubstr(intri + ":15: expected 'H_01' as the image height in pixels (a "
                                "non-negative integer), found '720.5'"));
  EXPECT_THAT(intri_with("W_01: 1280", "W_01: \"1280\""),
              HasSubstr(intri + ":16: expected 'W_01' as the image width in pixels"));
  EXPECT_THAT(intri_with("H_01: 720", "H_01: [720]"),
              HasSubstr(intri + ":15: expected 'H_01' as the image height in pixels (a "
                                "non-negative integer), found 'a list'"));
  EXPECT_THAT(intri_with("K_01: !!opencv-matrix", "K_01: 3\nX: !!opencv-matrix"),
              HasSubstr(intri + ":5: expected key 'K_01' as an opencv-matrix (rows, cols, dt, "
                                "data), found 'a scalar'"));
  EXPECT_THAT(intri_with("names:\n  - \"01\"", "names: \"01\""),
              HasSubstr(intri + ":3: expected 'names' as a list of camera names, found 'a "
                                "scalar'"));
  EXPECT_THAT(intri_with("  - \"01\"", "  - \"01\"\n  - ''"),
              HasSubstr(intri + ":5: expected camera names (non-empty strings) under 'names'"));
  EXPECT_THAT(extri_with("[0., -1., 0.,", "[0., -1.1, 0.,"),
              HasSubstr(extri + ":9: expected 'Rot_01' a rotation (orthonormal, determinant +1)"));
  EXPECT_THAT(extri_with("0., 0., 1.]", "0., 0., -1.]"),
              HasSubstr(extri + ":9: expected 'Rot_01' a rotation"));
  const std::string rodrigues =
      "R_01: !!opencv-matrix\n  rows: 3\n  cols: 1\n  dt: d\n"
      "  data: [1e200, 1e200, 0.]\n";
  EXPECT_THAT(error_of(kIntri, Replaced(kExtri, "Rot_01", "Other") + rodrigues),
              HasSubstr(extri + ":19: expected 'R_01' a Rodrigues vector of finite length"));
  EXPECT_THAT(extri_with("[0.1, -0.2, 3.0]", "[0.1, -0.2, 1e306]"),
              HasSubstr(extri + ":14: expected 'T_01' finite in millimetres"));
}

TEST(OpenCvYaml, TruncatedFilesAreErrorsNamingTheLine) {
  EXPECT_EQ(ErrorOf(kMatrix), "no error");
  // Every prefix is read or refused, never anything else.
  const std::string full = kMatrix;
  for (size_t n = 0; n < full.size(); ++n) {
    try {
      ParseOpenCvYaml("f.yml", full.substr(0, n));
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("f.yml")) << n;
    }
  }
  EXPECT_EQ(ErrorOf(""),
            "f.yml:1: expected '%YAML:1.0' (an OpenCV FileStorage YAML file), found 'an empty "
            "file'");
  EXPECT_THAT(ErrorOf(full.substr(0, full.find("       3."))),
              HasSubstr("f.yml:7: expected ']' closing 'data' of the opencv-matrix 'K' begun on "
                        "this line, found 'end of file'"));
  EXPECT_THAT(ErrorOf(full.substr(0, full.find("   data"))),
              HasSubstr("f.yml:3: expected 'rows', 'cols', 'dt' and 'data' in the opencv-matrix "
                        "'K', found 'no 'data''"));
  EXPECT_THAT(ErrorOf(full.substr(0, full.find("   rows"))),
              HasSubstr("f.yml:3: expected 'rows', 'cols', 'dt' and 'data' of the opencv-matrix "
                        "'K' on the lines below, indented"));
  EXPECT_THAT(ErrorOf(WithHeader("names:\n")), HasSubstr("f.yml:3: expected a value"));
  EXPECT_THAT(ErrorOf(WithHeader("s: \"abc\n")),
              HasSubstr("f.yml:3: expected a closing \" of the value of 's' on its line"));
}

TEST(OpenCvYaml, WrongRowsOrColsAreErrors) {
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "rows: 3", "rows: 2")),
              HasSubstr("f.yml:7: expected 'data' of the opencv-matrix 'K' with rows x cols = 6 "
                        "values, found '9 values'"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "cols: 3", "cols: 4")),
              HasSubstr("f.yml:7: expected 'data' of the opencv-matrix 'K' with rows x cols = 12 "
                        "values, found '9 values'"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "dt: d", "dt: \"3d\"")),
              HasSubstr("f.yml:7: expected 'data' of the opencv-matrix 'K' with rows x cols x "
                        "channels = 27 values"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "rows: 3", "rows: -1")),
              HasSubstr("f.yml:4: expected 'rows' of the opencv-matrix 'K' as an integer from 0 "
                        "to 1048576, found '-1'"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "cols: 3", "cols: 3.0")),
              HasSubstr("f.yml:5: expected 'cols' of the opencv-matrix 'K' as an integer"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "cols: 3", "cols: \"3\"")),
              HasSubstr("f.yml:5: expected 'cols' of the opencv-matrix 'K' as an integer"));
  EXPECT_THAT(
      ErrorOf(Replaced(kMatrix, "   cols: 3", "   cols: 3\n   rows: 3")),
      HasSubstr("f.yml:6: expected 'rows' once in the opencv-matrix 'K' (first on line 4)"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "   cols: 3", "   size: 3")),
              HasSubstr("f.yml:5: expected 'rows:', 'cols:', 'dt:' or 'data:' in the "
                        "opencv-matrix 'K', found 'size: 3'"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "   cols: 3", "    cols: 3")),
              HasSubstr("f.yml:5: expected 'rows', 'cols', 'dt' and 'data' of the opencv-matrix "
                        "'K' indented as the first (3 spaces)"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "dt: d", "dt: x")),
              HasSubstr("f.yml:6: expected 'dt' of the opencv-matrix 'K' as a type"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "dt: d", "dt: 0d")), HasSubstr("f.yml:6: expected 'dt'"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "dt: d", "dt: i")), "no error");
  EXPECT_THAT(ErrorOf(Replaced(Replaced(kMatrix, "dt: d", "dt: i"), "2.", "2.5")),
              HasSubstr("f.yml:7: expected values of type 'i' in 'data' of the opencv-matrix 'K', "
                        "found '2.5'"));
  EXPECT_THAT(ErrorOf(Replaced(Replaced(kMatrix, "dt: d", "dt: u"), "2.", "256")),
              HasSubstr("f.yml:7: expected values of type 'u'"));
  EXPECT_THAT(ErrorOf(Replaced(Replaced(kMatrix, "dt: d", "dt: f"), "2.", "1e39")),
              HasSubstr("f.yml:7: expected values of type 'f'"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "data: [ 1.,", "data: 1.")),
              HasSubstr("f.yml:7: expected 'data' of the opencv-matrix 'K' as a [list] of "
                        "numbers, found '1. 0., 2."));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "0., 1.,", "\"0\", 1.,")),
              HasSubstr("f.yml:7: expected finite numbers in 'data' of the opencv-matrix 'K', "
                        "found '\"0\"'"));
}

TEST(OpenCvYaml, UnterminatedOrMalformedListsAreErrors) {
  EXPECT_THAT(ErrorOf(WithHeader("K_01: [1, 2\n")),
              HasSubstr("f.yml:3: expected ']' closing the list 'K_01' begun on this line, found "
                        "'end of file'"));
  EXPECT_THAT(ErrorOf(WithHeader("K_01: [1, 2\nH: 3\n")),
              HasSubstr("f.yml:4: expected the rest of the list 'K_01' (begun on line 3) on lines "
                        "indented at least 2 more than its key, and a closing ']', found 'H: 3'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: [1,\n 2]\n")), HasSubstr("f.yml:4: expected the rest of"));
  EXPECT_EQ(ErrorOf(WithHeader("a: [1,\n  2]\n")), "no error");
  EXPECT_EQ(ErrorOf(Replaced(kMatrix, "       3.", "     3.")), "no error");
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "       3.", "    3.")), HasSubstr("f.yml:8: expected"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "       3.", "   3.")),
              HasSubstr("f.yml:8: expected the rest of 'data' of the opencv-matrix 'K' (begun on "
                        "line 7) on lines indented at least 2 more than its key"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "1., 0., 2.", "1. 0., 2.")),
              HasSubstr("f.yml:7: expected finite numbers in 'data' of the opencv-matrix 'K', "
                        "found '1. 0.'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: [1, , 2]\n")),
              HasSubstr("f.yml:3: expected a value in the list 'a', found ', 2]'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: [1, 2,]\n")),
              HasSubstr("f.yml:3: expected a value in the list 'a', found ']'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: [1, [2]]\n")),
              HasSubstr("f.yml:3: expected scalars in the list 'a' (nested lists and mappings are "
                        "outside the subset), found '[2]]'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: [1, 2] x\n")),
              HasSubstr("f.yml:3: expected the end of the line (or ' # comment') after the list "
                        "'a', found 'x'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: [1, 2\n  \"3\" ]\n")), HasSubstr("f.yml:4: expected ','"));
  EXPECT_EQ(ErrorOf(WithHeader("a: [1, # one\n  2 ]  # two\nb: []\n")), "no error");
  EXPECT_THAT(ErrorOf(WithHeader("names:\n  - a\n  - [b]\n")),
              HasSubstr("f.yml:5: expected an item of 'names' as a number or string"));
  EXPECT_THAT(
      ErrorOf(WithHeader("names:\n  - a\n   - b\n")),
      HasSubstr("f.yml:5: expected '- ' items of 'names' indented as the first (2 spaces)"));
  EXPECT_THAT(ErrorOf(WithHeader("names:\n- a\n")),
              HasSubstr("f.yml:4: expected the '- ' items of 'names' indented (OpenCV refuses "
                        "them at the key's indentation), found '- a'"));
  // OpenCV reads a comment after an unquoted word as part of the word.
  EXPECT_THAT(ErrorOf(WithHeader("names:\n  - a # c\n")),
              HasSubstr("f.yml:4: expected an item of 'names' without a comment after it (OpenCV "
                        "reads ' # ...' after an unquoted word as part of the word; quote it), "
                        "found 'a # c'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: [x, y # c\n  ]\n")),
              HasSubstr("f.yml:3: expected a value in the list 'a' without a comment after it"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "dt: d", "dt: d # c")),
              HasSubstr("f.yml:6: expected 'dt' of the opencv-matrix 'K' without a comment"));
  EXPECT_EQ(ErrorOf(WithHeader("names:\n  - \"a\" # c\n  - 1 # c\nb: 'x' # c\n")), "no error");
  EXPECT_THAT(ErrorOf(WithHeader("names:\n  - a\n  -\n")),
              HasSubstr("f.yml:5: expected a value after '- ' in 'names'"));
}

TEST(OpenCvYaml, TabsAndBinaryBytesAreErrors) {
  EXPECT_THAT(ErrorOf(WithHeader("names:\n\t- a\n")),
              HasSubstr("f.yml:4: expected spaces for indentation and separation (YAML has no "
                        "tabs), found 'a tab'"));
  EXPECT_THAT(ErrorOf(WithHeader("H: 1\t# c\n")), HasSubstr("f.yml:3: expected spaces"));
  EXPECT_THAT(ErrorOf(WithHeader("H: 1\nW: \xd2\n")),
              HasSubstr("f.yml:4: expected an ASCII text file (OpenCV FileStorage YAML), found "
                        "'byte 0xD2'"));
  EXPECT_THAT(ErrorOf(WithHeader(std::string("H: 1\0\n", 6))), HasSubstr("f.yml:3: expected an "
                                                                         "ASCII text file"));
  EXPECT_THAT(ErrorOf(WithHeader("H: 1\rW: 2\n")), HasSubstr("found 'byte 0x0D'"));
  EXPECT_THAT(ErrorOf("\xef\xbb\xbf%YAML:1.0\n"), HasSubstr("f.yml:1: expected an ASCII"));
}

TEST(OpenCvYaml, DeepIndentationAndNestingAreErrors) {
  // A mapping nested 2000 deep, and a line indented by a million spaces: refused at once.
  std::string deep = "%YAML:1.0\n";
  for (int i = 0; i < 2000; ++i) deep += std::string(i, ' ') + "a:\n";
  EXPECT_THAT(ErrorOf(deep), HasSubstr("f.yml:3: expected '- ' items of the list 'a' (nested "
                                       "mappings are outside the subset), found ' a:'"));
  EXPECT_THAT(ErrorOf(WithHeader("H: 1\n" + std::string(1000000, ' ') + "W: 2\n")),
              HasSubstr("f.yml:4: expected a key at the start of the line"));
  EXPECT_THAT(ErrorOf(WithHeader("K: !!opencv-matrix\n   rows:\n      a: 1\n")),
              HasSubstr("f.yml:4: expected 'rows' of the opencv-matrix 'K' on its line"));
  EXPECT_THAT(ErrorOf(WithHeader("H: 1\n   W: 2\n")),
              HasSubstr("f.yml:4: expected a key at the start of the line ('key: value'), found "
                        "'   W: 2'"));
  EXPECT_THAT(ErrorOf(WithHeader("names:\n  - - a\n")),
              HasSubstr("f.yml:4: expected an item of 'names' (a number, a plain word not starting "
                        "with '-', or a quoted string), found '- a'"));
  EXPECT_THAT(ErrorOf(WithHeader("names:\n  - a: 1\n")),
              HasSubstr("f.yml:4: expected the end of the line (or ' # comment') after an item of "
                        "'names'"));
  EXPECT_THAT(ErrorOf(WithHeader("m: {a: 1}\n")),
              HasSubstr("f.yml:3: expected a value: a number "
                        "or string, a [list], !!opencv-matrix"));
  EXPECT_THAT(ErrorOf(WithHeader("a: &x 1\nb: *x\n")), HasSubstr("f.yml:3: expected a value"));
  EXPECT_THAT(ErrorOf(WithHeader("a: !!str x\n")), HasSubstr("f.yml:3: expected a value"));
  EXPECT_THAT(ErrorOf(WithHeader("a: |\n  x\n")), HasSubstr("f.yml:3: expected a value"));
  EXPECT_THAT(ErrorOf(WithHeader("a: - 1\n")), HasSubstr("f.yml:3: expected the value of 'a'"));
  // OpenCV reads "-x" as a list of "x".
  EXPECT_THAT(ErrorOf(WithHeader("a: -x\n")),
              HasSubstr("f.yml:3: expected the value of 'a' (a number, a plain word not starting "
                        "with '-', or a quoted string), found '-x'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: [-x]\n")), HasSubstr("f.yml:3: expected a value in the list"));
}

TEST(OpenCvYaml, HugeCountsAreRefusedWithoutAllocating) {
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "rows: 3", "rows: 100000000000")),
              HasSubstr("f.yml:4: expected 'rows' of the opencv-matrix 'K' as an integer from 0 "
                        "to 1048576, found '100000000000'"));
  EXPECT_THAT(
      ErrorOf(Replaced(Replaced(kMatrix, "rows: 3", "rows: 1048576"), "cols: 3", "cols: 1048576")),
      HasSubstr("f.yml:7: expected 'data' of the opencv-matrix 'K' with rows x cols = "
                "1099511627776 values, found '9 values'"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "dt: d", "dt: 513d")), HasSubstr("f.yml:6: expected 'dt'"));
  std::string many = "%YAML:1.0\nK: !!opencv-matrix\n  rows: 1\n  cols: 1\n  dt: u\n  data: [0";
  for (int i = 0; i < kMaxOpenCvYamlValues; ++i) many += ",0";
  many += "]\n";
  EXPECT_THAT(ErrorOf(many), HasSubstr("f.yml:6: expected at most 1048576 values in 'data' of the "
                                       "opencv-matrix 'K'"));
  std::string items = "%YAML:1.0\nnames: [a";
  for (int i = 0; i < kMaxOpenCvYamlValues; ++i) items += ",a";
  items += "]\n";
  EXPECT_THAT(ErrorOf(items), HasSubstr("f.yml:2: expected at most 1048576 items in 'names'"));
  std::string keys = "%YAML:1.0\n";
  for (int i = 0; i <= kMaxOpenCvYamlKeys; ++i) keys += "k" + std::to_string(i) + ": 1\n";
  EXPECT_THAT(ErrorOf(keys), HasSubstr("f.yml:65538: expected at most 65536 keys, found 'k65536'"));
  EXPECT_THAT(ErrorOf(std::string(kMaxOpenCvYamlBytes + 1, ' ')),
              HasSubstr("f.yml: expected a file of at most 16 MiB, found '16777217 bytes'"));
}

TEST(OpenCvYaml, NonFiniteNumbersAreErrors) {
  // ".Nan" and the like start like numbers and are refused as they are read; "nan" is a word
  // until a number is asked for.
  for (const std::string value : {".Nan", ".nan", "nan", "NaN", ".Inf", "-.Inf", "inf", "1e309"}) {
    SCOPED_TRACE(value);
    const std::string in_data = ErrorOf(Replaced(kMatrix, "3., 0.", value + ", 0."));
    EXPECT_THAT(in_data, HasSubstr("f.yml:8: expected "));
    EXPECT_THAT(in_data, HasSubstr("'data' of the opencv-matrix 'K'"));
    EXPECT_THAT(in_data, HasSubstr("finite number"));
    EXPECT_THAT(in_data, HasSubstr("found '" + value + "'"));
    const std::string text = Replaced(kMatrix, "H: 940", "H: " + value);
    std::string error = ErrorOf(text);
    if (error == "no error") {
      const OpenCvYamlFile file = ParseOpenCvYaml("f.yml", text);
      try {
        file.Number(file.Find("H")->scalar, "'H' as a height");
      } catch (const Error& e) {
        error = e.what();
      }
    }
    EXPECT_THAT(error, HasSubstr("f.yml:9: expected "));
    EXPECT_THAT(error, HasSubstr("(a finite number"));
    EXPECT_THAT(error, HasSubstr("found '" + value + "'"));
  }
}

// OpenCV reads a plain scalar that starts like a number as one (strtol with base 0 when no '.'
// or 'e' follows the digits): those it would read otherwise than we do are refused.
TEST(OpenCvYaml, NumbersOpenCvReadsOtherwiseAreErrors) {
  for (const std::string value :
       {"010", "-01", "0x10", "1a", "4294967297", "1E5", "1.5.5", "1e", ".5e", "+.x", "12 34"}) {
    SCOPED_TRACE(value);
    EXPECT_THAT(ErrorOf(WithHeader("H: " + value + "\n")),
                HasSubstr("f.yml:3: expected the value of 'H' (a finite number: OpenCV reads "
                          "plain scalars that start with a digit, '+', '-' or '.' as numbers; "
                          "quote strings), found '" +
                          value + "'"));
  }
  EXPECT_THAT(ErrorOf(WithHeader("names:\n  - 01\n")),
              HasSubstr("f.yml:4: expected an item of 'names' (a finite number"));
  for (const std::string value : {"0", "-0", "+5", "10", "-2147483648", "1.5E5", "01.5", ".5",
                                  "-.5", "5.", "1e5", "1.e-5", "x1", "+x"}) {
    EXPECT_EQ(ErrorOf(WithHeader("H: " + value + "\nnames: [\"01\", " + value + "]\n")), "no error")
        << value;
  }
}

TEST(OpenCvYaml, DuplicateKeysAreErrors) {
  EXPECT_THAT(ErrorOf(std::string(kMatrix) + "K: 1\n"),
              HasSubstr("f.yml:10: expected each key once (first 'K' on line 3), found 'K again'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: 1\nb: 2\na: [3]\n")),
              HasSubstr("f.yml:5: expected each key once (first 'a' on line 3)"));
  EXPECT_THAT(ErrorOf(Replaced(kMatrix, "   dt: d", "   dt: d\n   dt: f")),
              HasSubstr("f.yml:7: expected 'dt' once in the opencv-matrix 'K' (first on line 6)"));
}

TEST(OpenCvYaml, OtherSyntaxOutsideTheSubsetIsAnError) {
  EXPECT_THAT(ErrorOf("K: 1\n"),
              HasSubstr("f.yml:1: expected '%YAML:1.0' on the first line (an OpenCV FileStorage "
                        "YAML file), found 'K: 1'"));
  EXPECT_THAT(ErrorOf("%YAML:2.0\n"), HasSubstr("f.yml:1: expected '%YAML:1.0'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: 1\n---\nb: 2\n")),
              HasSubstr("f.yml:4: expected one document ('---' once, before the first key)"));
  EXPECT_THAT(ErrorOf(WithHeader("a:1\n")), HasSubstr("f.yml:3: expected a space after 'a:'"));
  EXPECT_THAT(ErrorOf(WithHeader("a b: 1\n")),
              HasSubstr("f.yml:3: expected ':' after the key 'a'"));
  EXPECT_THAT(ErrorOf(WithHeader("\"a\": 1\n")), HasSubstr("f.yml:3: expected a key"));
  EXPECT_THAT(ErrorOf(WithHeader("1a: 1\n")), HasSubstr("f.yml:3: expected a key"));
  EXPECT_THAT(ErrorOf(WithHeader("a: x#y\n")),
              HasSubstr("f.yml:3: expected the end of the line (or ' # comment') after the value "
                        "of 'a', found '#y'"));
  EXPECT_THAT(ErrorOf(WithHeader("a: \"x\\u0041\"\n")), HasSubstr("f.yml:3: expected an escape"));
  EXPECT_THAT(ErrorOf(WithHeader("...\n")), HasSubstr("f.yml:3: expected a key"));
  // What is inside: escapes, '' in single quotes, comments after values, spaces in words.
  const OpenCvYamlFile file = ParseOpenCvYaml(
      "f.yml", WithHeader("a: \"x\\\"y\\\\z\\n\"  # c\nb: 'it''s'\nc: cam b  \nd: -1.5e+3\n"));
  EXPECT_EQ(file.Find("a")->scalar.text, "x\"y\\z\n");
  EXPECT_EQ(file.Find("b")->scalar.text, "it's");
  EXPECT_EQ(file.Find("c")->scalar.text, "cam b");
  EXPECT_EQ(file.Number(file.Find("d")->scalar, "d"), -1500.0);
  EXPECT_THAT(ErrorOf(WithHeader("a: \"1\"\n")), "no error");
  try {
    const OpenCvYamlFile quoted = ParseOpenCvYaml("f.yml", WithHeader("a: \"1\"\n"));
    quoted.Number(quoted.Find("a")->scalar, "'a'");
    ADD_FAILURE() << "a quoted number is a string";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("f.yml:3: expected 'a' (a finite number), found '\"1\"'"));
  }
}

// Inputs the fuzzers found (tests/fuzz/regressions/opencv_cameras/, some of which OpenCV 4.6's
// own parser never returned from): each file of each pair is now an Error, quickly.
TEST(OpenCvYaml, FuzzFindingsAreQuickErrors) {
  const std::filesystem::path dir = testing::SourcePath("tests/fuzz/regressions/opencv_cameras");
  int findings = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("finding", 0) != 0) continue;
    SCOPED_TRACE(name);
    const std::string input = ReadFileToString(entry.path().string());
    const size_t split = input.find("\n===\n");
    const std::string tmp = testing::TempDir("opencv_yaml_finding");
    const std::string intri = tmp + "/intri.yml", extri = tmp + "/extri.yml";
    std::ofstream(intri, std::ios::binary)
        << (split == std::string::npos ? input : input.substr(0, split));
    std::ofstream(extri, std::ios::binary)
        << (split == std::string::npos ? input : input.substr(split + 5));
    const auto start = std::chrono::steady_clock::now();
    try {
      ReadOpenCvCameras(intri, extri);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      // One line naming the file that was refused.
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      EXPECT_THAT(e.what(), HasSubstr(tmp)) << e.what();
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 1.0);
    ++findings;
  }
  EXPECT_GE(findings, 4);
}

// Time is linear in the input: a 4 MB file of 300 000 list items and 20 000 matrices.
TEST(OpenCvYaml, LargeFilesAreReadInLinearTime) {
  std::string text = "%YAML:1.0\n---\nnames:\n";
  for (int i = 0; i < 300000; ++i) text += "   - \"" + std::to_string(i) + "\"\n";
  for (int i = 0; i < 20000; ++i) {
    text += "K_" + std::to_string(i) +
            ": !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., "
            "6.4370000000000005e+02, 0., 1450.,\n       4.6719999999999999e+02, 0., 0., 1. ]\n";
  }
  const auto start = std::chrono::steady_clock::now();
  const OpenCvYamlFile file = ParseOpenCvYaml("big.yml", text);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(file.Find("names")->list.size(), 300000u);
  EXPECT_EQ(file.values.size(), 20001u);
  EXPECT_LT(seconds, 20.0);  // about 0.3 s in Release; generous for sanitizer builds
}

}  // namespace
}  // namespace deepcap
