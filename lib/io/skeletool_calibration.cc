#include "io/skeletool_calibration.h"

#include <Eigen/Core>
#include <Eigen/LU>  // determinant
#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/skeletool_text.h"

namespace deepcap {
namespace {

constexpr const char* kHeader = "Skeletool Camera Calibration File V1.0";

using Matrix4Rows = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;

// `count` numbers following the keyword in tokens[0]. The original writes them on the keyword's
// line; values wrapped onto the following lines are accepted too.
std::vector<double> ReadNumbers(TextFile* file, std::vector<std::string_view>* tokens, int count,
                                const std::string& keyword) {
  const std::string what = std::to_string(count) + " numbers after '" + keyword + "'";
  std::vector<double> values;
  size_t next = 1;
  while (true) {
    for (; next < tokens->size(); ++next) {
      if (static_cast<int>(values.size()) == count) {
        file->Fail(what, std::to_string(values.size() + tokens->size() - next) + " numbers");
      }
      values.push_back(file->ParseDouble((*tokens)[next], what.c_str()));
    }
    if (static_cast<int>(values.size()) == count) return values;
    file->RequireTokens(tokens, what + " (found " + std::to_string(values.size()) + ")");
    next = 0;
  }
}

int ParseSize(const TextFile& file, std::string_view token) {
  // Some writers print sizes as decimals ("1285.0").
  double value;
  if (!ParseDouble(token, &value) || value < 0 || value > 1e9 || std::floor(value) != value) {
    file.Fail("an image size in pixels (a non-negative integer)", token);
  }
  return static_cast<int>(value);
}

// Distortion coefficients beyond this magnitude are no lens (real ones, rational terms included,
// stay within a few hundred) and overflow the projection.
constexpr double kMaxDistortion = 1e6;

void CheckDistortion(const TextFile& file, const std::vector<double>& values, const char* what) {
  for (double v : values) {
    if (!(std::abs(v) <= kMaxDistortion))
      file.Fail(std::string(what) + " within +-1e6", FormatDouble(v));
  }
}

struct CameraBlock {
  Camera camera;
  int line = 0;  // of its `name` line
  bool has_size = false, has_intrinsic = false, has_extrinsic = false;
  bool animated = false;
  int frame_blocks = 0;  // `frame f` lines seen (animated cameras)
};

void SetIntrinsic(const TextFile& file, const std::vector<double>& values, Camera* camera) {
  const Matrix4Rows m = Eigen::Map<const Matrix4Rows>(values.data());
  const bool pinhole = m(1, 0) == 0 && m(2, 0) == 0 && m(2, 1) == 0 && m(2, 2) == 1 &&
                       m(0, 3) == 0 && m(1, 3) == 0 && m(2, 3) == 0 &&
                       m.row(3) == Eigen::RowVector4d(0, 0, 0, 1);
  if (!pinhole) {
    file.Fail("an intrinsic matrix 'fx s cx 0  0 fy cy 0  0 0 1 0  0 0 0 1'");
  }
  if (!(m(0, 0) > 0 && m(1, 1) > 0)) {
    file.Fail("positive focal lengths fx, fy (pixels) in the intrinsic matrix",
              "fx " + FormatDouble(m(0, 0)) + ", fy " + FormatDouble(m(1, 1)));
  }
  camera->SetK(m.topLeftCorner<3, 3>());
}

void SetExtrinsic(const TextFile& file, const std::vector<double>& values, Camera* camera) {
  const Matrix4Rows m = Eigen::Map<const Matrix4Rows>(values.data());
  if (!(m(3, 0) == 0 && m(3, 1) == 0 && m(3, 2) == 0 && m(3, 3) == 1)) {
    file.Fail("an extrinsic matrix with last row '0 0 0 1'");
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  // Files print about seven digits, so the rotation is orthonormal only to that precision. It is
  // kept as written so that a round trip is exact.
  if (!((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-4 && r.determinant() > 0)) {
    file.Fail("a rotation (orthonormal, determinant +1) in the extrinsic's upper-left 3x3");
  }
  camera->cam_from_world.rotation = r;
  camera->cam_from_world.translation = m.topRightCorner<3, 1>();
}

void Finish(const TextFile& file, CameraBlock* block, Rig* rig) {
  const char* missing = !block->has_size        ? "size"
                        : !block->has_intrinsic ? "intrinsic"
                        : !block->has_extrinsic ? "extrinsic"
                                                : nullptr;
  if (missing != nullptr) {
    ThrowFileError(file.name(), block->line,
                   std::string("'") + missing + "' for camera '" + block->camera.name + "'");
  }
  rig->cameras.push_back(std::move(block->camera));
}

Rig ParseCalibration(TextFile* file) {
  Rig rig;
  ExpectSkeletoolHeader(file, kHeader);
  std::vector<std::string_view> tokens;
  CameraBlock block;
  bool open = false;
  while (file->NextTokens(&tokens)) {
    const std::string_view key = tokens[0];
    if (key == "name") {
      if (open) Finish(*file, &block, &rig);
      if (tokens.size() != 2) file->Fail("'name NAME'", JoinTokens(tokens));
      block = CameraBlock();
      block.camera.name = std::string(tokens[1]);
      block.line = file->line_number();
      if (rig.Find(block.camera.name) >= 0) {
        file->Fail("a camera name not used before", tokens[1]);
      }
      open = true;
      continue;
    }
    if (!open) file->Fail("'name NAME' to start a camera", JoinTokens(tokens));
    Camera& camera = block.camera;
    // An animated camera has `frame f` blocks; the model holds one calibration, so the first
    // frame's is kept and later frames are checked and dropped.
    const bool keep = !block.animated || block.frame_blocks <= 1;
    if (key == "sensor") {
      const std::vector<double> v = ReadNumbers(file, &tokens, 2, "sensor");
      camera.sensor_width_mm = v[0];
      camera.sensor_height_mm = v[1];
    } else if (key == "size") {
      if (tokens.size() != 3) file->Fail("'size WIDTH HEIGHT'", JoinTokens(tokens));
      camera.width = ParseSize(*file, tokens[1]);
      camera.height = ParseSize(*file, tokens[2]);
      block.has_size = true;
    } else if (key == "animated") {
      if (tokens.size() != 2 || (tokens[1] != "0" && tokens[1] != "1")) {
        file->Fail("'animated 0' or 'animated 1'", JoinTokens(tokens));
      }
      block.animated = tokens[1] == "1";
    } else if (key == "frame") {
      if (!block.animated) file->Fail("'frame' only after 'animated 1'", JoinTokens(tokens));
      if (tokens.size() != 2) file->Fail("'frame F'", JoinTokens(tokens));
      ParseFrameIndex(*file, tokens[1]);
      ++block.frame_blocks;
    } else if (key == "intrinsic") {
      const std::vector<double> v = ReadNumbers(file, &tokens, 16, "intrinsic");
      if (keep) SetIntrinsic(*file, v, &camera);
      block.has_intrinsic = true;
    } else if (key == "extrinsic") {
      const std::vector<double> v = ReadNumbers(file, &tokens, 16, "extrinsic");
      if (keep) SetExtrinsic(*file, v, &camera);
      block.has_extrinsic = true;
    } else if (key == "radial") {
      // The original holds one coefficient (k1); a second (k2) is accepted from our writer.
      if (tokens.size() != 2 && tokens.size() != 3) file->Fail("'radial K1'", JoinTokens(tokens));
      const double k1 = file->ParseDouble(tokens[1], "radial distortion k1");
      const double k2 = tokens.size() == 3 ? file->ParseDouble(tokens[2], "radial k2") : 0.0;
      CheckDistortion(*file, {k1, k2}, "radial distortion coefficients");
      if (keep) {
        camera.k1 = k1;
        camera.k2 = k2;
      }
    } else if (key == "distortion") {
      // deepcap's extension for OpenCV calibrations: k1 k2 p1 p2 k3 k4 k5 k6.
      const std::vector<double> v = ReadNumbers(file, &tokens, 8, "distortion");
      CheckDistortion(*file, v, "distortion coefficients");
      if (keep) camera.SetDistortionCoefficients(v);
    } else {
      file->Fail(
          "a camera keyword (name, sensor, size, animated, frame, intrinsic, extrinsic, "
          "radial, distortion)",
          key);
    }
  }
  if (open) Finish(*file, &block, &rig);
  if (rig.cameras.empty()) file->Fail("at least one camera ('name NAME')");
  return rig;
}

void AppendNumbers(std::string* out, const double* values, int count) {
  for (int i = 0; i < count; ++i) {
    *out += ' ';
    AppendDouble(out, values[i]);
  }
}

}  // namespace

Rig ReadSkeletoolCalibration(const std::string& path) {
  TextFile file(path);
  return ParseCalibration(&file);
}

Rig ParseSkeletoolCalibration(const std::string& name, std::string contents) {
  TextFile file(name, std::move(contents));
  return ParseCalibration(&file);
}

void WriteSkeletoolCalibration(const std::string& path, const Rig& rig) {
  if (rig.cameras.empty()) throw Error(path + ": cannot write a calibration without cameras");
  std::string out = std::string(kHeader) + "\n";
  for (const Camera& camera : rig.cameras) {
    CheckWritableName(path, "camera", camera.name);
    out += "name          " + camera.name + "\n";
    out += "  sensor     ";
    const double sensor[2] = {camera.sensor_width_mm, camera.sensor_height_mm};
    AppendNumbers(&out, sensor, 2);
    out += "\n  size        " + std::to_string(camera.width) + ' ' + std::to_string(camera.height);
    out += "\n  animated    0\n  intrinsic  ";
    Matrix4Rows k = Matrix4Rows::Identity();
    k.topLeftCorner<3, 3>() = camera.K();
    AppendNumbers(&out, k.data(), 16);
    out += "\n  extrinsic  ";
    const Matrix4Rows e = camera.cam_from_world.ToMatrix();
    AppendNumbers(&out, e.data(), 16);
    out += "\n  radial     ";
    // k2 only when set: the original reads a `radial` line only when it has one value.
    const double radial[2] = {camera.k1, camera.k2};
    AppendNumbers(&out, radial, camera.k2 != 0 ? 2 : 1);
    out += '\n';
    // The full model only when a term beyond k1, k2 is set, so plain files stay the original's.
    if (camera.p1 != 0 || camera.p2 != 0 || camera.k3 != 0 || camera.k4 != 0 || camera.k5 != 0 ||
        camera.k6 != 0) {
      out += "  distortion ";
      const std::vector<double> c = camera.DistortionCoefficients();
      AppendNumbers(&out, c.data(), 8);
      out += '\n';
    }
  }
  WriteStringAtomically(path, out);
}

}  // namespace deepcap
