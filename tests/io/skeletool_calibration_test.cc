#include "io/skeletool_calibration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "core/error.h"
#include "core/text_file.h"
#include "test_data.h"
#include "text_edit.h"

namespace deepcap {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// The original's layout (values of our own): keyword, then the numbers on the same line.
constexpr const char* kCalibration =
    "Skeletool Camera Calibration File V1.0\n"                              // 1
    "name          0\n"                                                     // 2
    "  sensor      14.1864 10.3776\n"                                       // 3
    "  size        1285 940\n"                                              // 4
    "  animated    0\n"                                                     // 5
    "  intrinsic   766.25 0 635.5 0 0 765.75 448.125 0 0 0 1 0 0 0 0 1 \n"  // 6
    "  extrinsic   0 0 -1 700 0 1 0 150 1 0 0 4800 0 0 0 1 \n"              // 7
    "  radial      -0.125\n"                                                // 8
    "name          cam1\n"                                                  // 9
    "  sensor      10 10\n"                                                 // 10
    "  size        640 480\n"                                               // 11
    "  animated    0\n"                                                     // 12
    "  intrinsic   500 0.5 320 0 0 510 240 0 0 0 1 0 0 0 0 1\n"             // 13
    "  extrinsic   1 0 0 0 0 1 0 0 0 0 1 3000 0 0 0 1\n"                    // 14
    "  radial      0\n";                                                    // 15

using testing::Replace;

std::string ParseError(const std::string& contents) {
  try {
    ParseSkeletoolCalibration("rig.calibration", contents);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

void ExpectSameRig(const Rig& a, const Rig& b) {
  ASSERT_EQ(a.Size(), b.Size());
  for (int c = 0; c < a.Size(); ++c) {
    const Camera& x = a.cameras[c];
    const Camera& y = b.cameras[c];
    SCOPED_TRACE(x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.height, y.height);
    EXPECT_EQ(x.fx, y.fx);
    EXPECT_EQ(x.fy, y.fy);
    EXPECT_EQ(x.cx, y.cx);
    EXPECT_EQ(x.cy, y.cy);
    EXPECT_EQ(x.skew, y.skew);
    EXPECT_EQ(x.DistortionCoefficients(), y.DistortionCoefficients());
    EXPECT_EQ(x.k2, y.k2);
    EXPECT_EQ(x.sensor_width_mm, y.sensor_width_mm);
    EXPECT_EQ(x.sensor_height_mm, y.sensor_height_mm);
    EXPECT_EQ(x.cam_from_world.rotation, y.cam_from_world.rotation);  // exact
    EXPECT_EQ(x.cam_from_world.translation, y.cam_from_world.translation);
  }
}

// Three cameras on a circle of radius 4 m around the origin, looking at it.
Rig SyntheticRig() {
  Rig rig;
  for (int c = 0; c < 3; ++c) {
    Camera camera;
    camera.name = "cam" + std::to_string(c);
    camera.width = 1285 + c;
    camera.height = 940 - c;
    camera.fx = 1500.0 / 3.0 + c;
    camera.fy = 1500.1 + c;
    camera.cx = 642.7;
    camera.cy = 470.0 + 0.1 * c;
    camera.skew = c == 2 ? 0.25 : 0.0;
    camera.k1 = -0.1 * c;
    camera.k2 = c == 1 ? 0.01 : 0.0;
    if (c == 2) camera.SetDistortionCoefficients({-0.2, 0.05, 0.037, -0.01, 0.3, 0.1, 0, 0.02});
    camera.sensor_width_mm = 14.1864;
    camera.sensor_height_mm = 10.3776;
    const double angle = 2.0 * M_PI * c / 3.0;
    const Eigen::Vector3d center(4000 * std::sin(angle), 1200, 4000 * std::cos(angle));
    // Camera z towards the origin; world_from_cam rotation columns are the camera axes.
    const Eigen::Vector3d z = -center.normalized();
    const Eigen::Vector3d x = Eigen::Vector3d(0, -1, 0).cross(z).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d world_from_cam;
    world_from_cam << x, y, z;
    camera.cam_from_world.rotation = world_from_cam.transpose();
    camera.cam_from_world.translation = -(world_from_cam.transpose() * center);
    rig.cameras.push_back(camera);
  }
  return rig;
}

TEST(SkeletoolCalibration, ParsesTheOriginalLayout) {
  const Rig rig = ParseSkeletoolCalibration("rig.calibration", kCalibration);
  ASSERT_EQ(rig.Size(), 2);
  const Camera& cam = rig.cameras[0];
  EXPECT_EQ(cam.name, "0");
  EXPECT_EQ(cam.width, 1285);
  EXPECT_EQ(cam.height, 940);
  EXPECT_EQ(cam.sensor_width_mm, 14.1864);
  EXPECT_EQ(cam.sensor_height_mm, 10.3776);
  EXPECT_EQ(cam.fx, 766.25);
  EXPECT_EQ(cam.fy, 765.75);
  EXPECT_EQ(cam.cx, 635.5);
  EXPECT_EQ(cam.cy, 448.125);
  EXPECT_EQ(cam.skew, 0);
  EXPECT_EQ(cam.k1, -0.125);
  Eigen::Matrix3d r;
  r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  EXPECT_EQ(cam.cam_from_world.rotation, r);
  EXPECT_EQ(cam.cam_from_world.translation, Eigen::Vector3d(700, 150, 4800));
  // Extrinsic is world -> camera with t in mm: the centre is -R^T t.
  EXPECT_TRUE(cam.CenterInWorld().isApprox(Eigen::Vector3d(-4800, -150, 700)));
  EXPECT_EQ(rig.cameras[1].skew, 0.5);
  EXPECT_EQ(rig.Find("cam1"), 1);
  // A point on the optical axis projects to the principal point.
  const Eigen::Vector3d on_axis =
      rig.cameras[1].cam_from_world.Inverse() * Eigen::Vector3d(0, 0, 1000);
  EXPECT_TRUE(rig.cameras[1].Project<double>(on_axis).isApprox(Eigen::Vector2d(320, 240)));
}

TEST(SkeletoolCalibration, ToleratesLayoutVariations) {
  // Numbers wrapped onto the next lines, tabs, blank lines and CRLF line ends.
  std::string text = Replace(kCalibration, "0 0 -1 700 0 1 0 150 ", "0 0 -1 700\n 0 1 0 150\n");
  text = Replace(text, "  sensor      10 10", "\tsensor\t10\t10\n\n");
  const Rig lf = ParseSkeletoolCalibration("lf", kCalibration);
  ExpectSameRig(lf, ParseSkeletoolCalibration("wrapped", text));
  std::string crlf;
  for (char ch : std::string(kCalibration)) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  ExpectSameRig(lf, ParseSkeletoolCalibration("crlf", crlf));
}

TEST(SkeletoolCalibration, AnimatedCameraKeepsTheFirstFrame) {
  const std::string text =
      "Skeletool Camera Calibration File V1.0\n"
      "name 0\n  sensor 10 10\n  size 640 480\n  animated 1\n"
      "  frame 0\n"
      "    intrinsic 500 0 320 0 0 500 240 0 0 0 1 0 0 0 0 1\n"
      "    extrinsic 1 0 0 0 0 1 0 0 0 0 1 3000 0 0 0 1\n"
      "    radial 0.1\n"
      "  frame 1\n"
      "    intrinsic 600 0 320 0 0 600 240 0 0 0 1 0 0 0 0 1\n"
      "    extrinsic 1 0 0 0 0 1 0 0 0 0 1 4000 0 0 0 1\n"
      "    radial 0.2\n";
  const Rig rig = ParseSkeletoolCalibration("animated.calibration", text);
  ASSERT_EQ(rig.Size(), 1);
  EXPECT_EQ(rig.cameras[0].fx, 500);
  EXPECT_EQ(rig.cameras[0].cam_from_world.translation.z(), 3000);
  EXPECT_EQ(rig.cameras[0].k1, 0.1);
}

TEST(SkeletoolCalibration, RoundTripIsExact) {
  const std::string dir = testing::TempDir("skeletool_calibration");
  const Rig rig = SyntheticRig();
  WriteSkeletoolCalibration(dir + "/rig.calibration", rig);
  const std::string written = ReadFileToString(dir + "/rig.calibration");
  EXPECT_EQ(written.rfind("Skeletool Camera Calibration File V1.0\n", 0), 0u);
  // The full model is written for the camera that needs it only (cam2).
  EXPECT_EQ(written.find("distortion"), written.rfind("distortion"));
  EXPECT_GT(written.find("distortion"), written.find("name          cam2"));
  const Rig again = ReadSkeletoolCalibration(dir + "/rig.calibration");
  ExpectSameRig(rig, again);
  // Projections agree to the bit as well.
  const Eigen::Vector3d point(100, 900, -50);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(rig.cameras[c].Project<double>(point), again.cameras[c].Project<double>(point));
  }
  WriteSkeletoolCalibration(dir + "/again.calibration", again);
  EXPECT_EQ(written, ReadFileToString(dir + "/again.calibration"));
}

TEST(SkeletoolCalibration, WriterRefusesBadNames) {
  const std::string path = testing::TempDir("skeletool_calibration_bad") + "/rig.calibration";
  Rig rig = SyntheticRig();
  rig.cameras[1].name = "left cam";
  try {
    WriteSkeletoolCalibration(path, rig);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("rig.calibration"), HasSubstr("left cam")));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_THROW(WriteSkeletoolCalibration(path, Rig()), Error);
}

TEST(SkeletoolCalibration, WrongHeader) {
  EXPECT_THAT(ParseError(Replace(kCalibration, "Calibration File V1.0", "Calibration V1.0")),
              AllOf(HasSubstr("rig.calibration:1:"),
                    HasSubstr("expected header 'Skeletool Camera Calibration File V1.0'")));
  EXPECT_THAT(ParseError("Skeletool Camera Calibration File V1.0\n"),
              AllOf(HasSubstr("rig.calibration"), HasSubstr("at least one camera")));
  EXPECT_THAT(ParseError("Skeletool Camera Calibration File V1.0\n  size 640 480\n"),
              AllOf(HasSubstr("rig.calibration:2:"), HasSubstr("'name NAME'")));
}

TEST(SkeletoolCalibration, TruncatedFile) {
  const std::string text = kCalibration;
  // The second camera stops after its intrinsic line.
  EXPECT_THAT(ParseError(text.substr(0, text.find("  extrinsic   1 0 0"))),
              AllOf(HasSubstr("rig.calibration:9:"), HasSubstr("'extrinsic' for camera 'cam1'")));
  // The file ends inside the numbers.
  EXPECT_THAT(ParseError(text.substr(0, text.find(" 0 0 0 1\n  radial      0\n"))),
              AllOf(HasSubstr("rig.calibration:15:"), HasSubstr("16 numbers after 'extrinsic'"),
                    HasSubstr("found 12"), HasSubstr("file ends early")));
}

TEST(SkeletoolCalibration, BadNumber) {
  EXPECT_THAT(ParseError(Replace(kCalibration, "766.25", "766,25")),
              AllOf(HasSubstr("rig.calibration:6:"), HasSubstr("after 'intrinsic'"),
                    HasSubstr("'766,25'")));
  EXPECT_THAT(ParseError(Replace(kCalibration, "size        640 480", "size 640.5 480")),
              AllOf(HasSubstr("rig.calibration:11:"), HasSubstr("image size")));
  EXPECT_THAT(ParseError(Replace(kCalibration, "radial      0\n", "radial      zero\n")),
              AllOf(HasSubstr("rig.calibration:15:"), HasSubstr("k1")));
}

TEST(SkeletoolCalibration, WrongCount) {
  EXPECT_THAT(ParseError(Replace(kCalibration, "3000 0 0 0 1", "3000 0 0 0 1 7")),
              AllOf(HasSubstr("rig.calibration:14:"), HasSubstr("16 numbers after 'extrinsic'"),
                    HasSubstr("found '17 numbers'")));
  EXPECT_THAT(ParseError(Replace(kCalibration, "size        1285 940", "size 1285")),
              AllOf(HasSubstr("rig.calibration:4:"), HasSubstr("'size WIDTH HEIGHT'")));
}

// Issue 15: a NaN focal length or translation, radial 1e308, and fx <= 0 were accepted and
// projected NaN or garbage.
TEST(SkeletoolCalibration, RefusesDegenerateCameras) {
  EXPECT_THAT(ParseError(Replace(kCalibration, "766.25", "nan")),
              HasSubstr("rig.calibration:6: expected 16 numbers after 'intrinsic' (a finite "
                        "number), found 'nan'"));
  EXPECT_THAT(ParseError(Replace(kCalibration, "1 0 0 4800", "1 0 0 NaN")),
              HasSubstr("rig.calibration:7: expected 16 numbers after 'extrinsic' (a finite "
                        "number), found 'NaN'"));
  EXPECT_THAT(ParseError(Replace(kCalibration, "1 0 0 4800", "1 0 0 inf")),
              HasSubstr("rig.calibration:7: expected 16 numbers after 'extrinsic' (a finite"));
  EXPECT_THAT(ParseError(Replace(kCalibration, "radial      -0.125", "radial      1e308")),
              HasSubstr("rig.calibration:8: expected radial distortion coefficients within +-1e6, "
                        "found '1e+308'"));
  EXPECT_THAT(ParseError(Replace(kCalibration, "radial      0\n", "radial      0 -2e6\n")),
              HasSubstr("rig.calibration:15: expected radial distortion coefficients within"));
  EXPECT_THAT(ParseError(Replace(kCalibration, "radial      0\n",
                                 "radial      0\n  distortion 0 0 0 0 0 1e300 0 0\n")),
              HasSubstr("rig.calibration:16: expected distortion coefficients within +-1e6"));
  EXPECT_THAT(ParseError(Replace(kCalibration, "766.25", "0")),
              HasSubstr("rig.calibration:6: expected positive focal lengths fx, fy (pixels) in the "
                        "intrinsic matrix, found 'fx 0, fy 765.75'"));
  EXPECT_THAT(ParseError(Replace(kCalibration, "0 0 510 240", "0 0 -510 240")),
              HasSubstr("rig.calibration:13: expected positive focal lengths fx, fy (pixels) in "
                        "the intrinsic matrix, found 'fx 500, fy -510'"));
  // Real strong terms stay readable (OpenCV fits give k2 = -7 and rational terms of hundreds).
  EXPECT_NO_THROW(ParseSkeletoolCalibration(
      "rig.calibration", Replace(kCalibration, "radial      0\n",
                                 "radial      0\n  distortion 0.5 -7 0 0 3 400 -250 90\n")));
}

TEST(SkeletoolCalibration, OtherBadInput) {
  EXPECT_THAT(
      ParseError(Replace(kCalibration, "0 0 -1 700 0 1 0 150 1 0 0", "0 0 -1 700 0 1 0 150 2 0 0")),
      AllOf(HasSubstr("rig.calibration:7:"), HasSubstr("a rotation")));
  EXPECT_THAT(ParseError(Replace(kCalibration, "766.25 0 635.5 0 0", "766.25 0 635.5 0 1")),
              AllOf(HasSubstr("rig.calibration:6:"), HasSubstr("intrinsic matrix")));
  EXPECT_THAT(ParseError(Replace(kCalibration, "  radial      -0.125", "  polynomial 3 1 2 3")),
              AllOf(HasSubstr("rig.calibration:8:"), HasSubstr("camera keyword"),
                    HasSubstr("'polynomial'")));
  EXPECT_THAT(ParseError(Replace(kCalibration, "name          cam1", "name          0")),
              AllOf(HasSubstr("rig.calibration:9:"), HasSubstr("not used before")));
  EXPECT_THAT(ParseError(Replace(kCalibration, "animated    0\n  intrinsic   500",
                                 "animated    0\n  frame 3\n  intrinsic   500")),
              AllOf(HasSubstr("rig.calibration:13:"), HasSubstr("'animated 1'")));
}

}  // namespace
}  // namespace deepcap
